# rocket120: the FLIP paper's 120-agent rocket (10 rings of 8, a nose cone and four fins, 1.5 m
# between neighbours) flies 45 m along +x, nose first, through a sparse forest. Clock at 0.5 of
# real time with 25 Hz ticks on 2 cores. The format is docs/scenario_format.md.
name: rocket120
seed: 120
duration_s: 110
timeout_s: 900

agents:
  count: 120
  radius_m: 0.15
  start_center: [0, 0, 8]
  goal_center: [45, 0, 8]
  formation:
    shape: rocket
    spacing_m: 1.5

world:
  map:
    kind: forest
    forest:
      region_min: [14, -12, 0]
      region_max: [30, 12, 16]
      obstacle_count: 10
      radius_m: [0.25, 0.4]
      height_m: [15, 16]
      resolution_m: 0.1
  clock: {real_time_factor: 0.5, tick_hz: 25}

planner: {method: flip, max_vel: 1.8, max_acc: 4.0}

recorder: {rate_hz: 10}
