# The FLIP paper's shapes at 20 agents: heart, cube, cone and random 3D through the smoke20
# forest, 20 runs each, FLIP against the complete-graph Laplacian (docs/results.md). The clock
# runs at 4x real time: a 20-agent flight keeps up on 2 cores (docs/experiments.md, "Pace").
name: shapes20
base: ../smoke20.yaml
axes:
  agents.formation.shape: [heart, cube, cone, random]
  planner.method: [flip, laplacian]
set:
  world.clock.real_time_factor: 4
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
