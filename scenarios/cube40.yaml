# cube40: 40 agents in a cube formation fly 30 m along +x through a seeded forest; a scale
# scenario (real-time factor 1 on 2 cores). The format is docs/scenario_format.md.
name: cube40
seed: 40
duration_s: 50
timeout_s: 240

agents:
  count: 40
  radius_m: 0.15
  start_center: [0, 0, 3.7]
  goal_center: [30, 0, 3.7]
  formation:
    shape: cube
    spacing_m: 1.8

world:
  map:
    kind: forest
    forest:
      region_min: [8, -9, 0]
      region_max: [22, 9, 8]
      obstacle_count: 14
      radius_m: [0.25, 0.4]
      height_m: [7, 8]
      resolution_m: 0.1
  clock:
    real_time_factor: 1
    tick_hz: 50

planner:
  method: flip
  max_vel: 1.8
  max_acc: 4.0

recorder:
  rate_hz: 10
