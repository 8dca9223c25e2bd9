# The FLIP paper's shapes at 20 agents: heart, cube, cone and random 3D, 20 runs each, FLIP against
# the complete-graph Laplacian (docs/results.md). smoke20's flight, lifted to 6 m with its trunks
# made 11-12 m tall, so that the random shape (about 4 m around its centre) starts above the
# ground and every shape meets the same forest. The clock runs at 4x real time: a 20-agent flight
# keeps up on 2 cores (docs/experiments.md, "Pace").
name: shapes20
base: ../smoke20.yaml
axes:
  agents.formation.shape: [heart, cube, cone, random]
  planner.method: [flip, laplacian]
set:
  agents.start_center: [0, 0, 6]
  agents.goal_center: [30, 0, 6]
  world.map.forest.region_max: [22, 6, 12]
  world.map.forest.height_m: [11, 12]
  world.clock.real_time_factor: 4
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
