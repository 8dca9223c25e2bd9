# The FLIP paper's elongated rectangle (13.5 m x 1.5 m, 10 agents along each long edge) without
# and with obstacles, FLIP against the complete-graph Laplacian (paper: FLIP 0.028 without
# obstacles; the Laplacian deforms along the short axis). docs/results.md.
name: rectangle
base: bases/rectangle20.yaml
axes:
  world.map:
    - {kind: empty}
    - {kind: forest, forest: {region_min: [8, -10, 0], region_max: [22, 10, 6], obstacle_count: 10, radius_m: [0.25, 0.4], height_m: [5, 6], resolution_m: 0.1}}
  planner.method: [flip, laplacian]
set:
  world.clock.real_time_factor: 2
seeds: [1, 2, 3]
