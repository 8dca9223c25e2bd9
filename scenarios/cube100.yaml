# cube100: 100 agents in a cube formation fly 30 m along +x through a seeded forest; a scale
# scenario (real-time factor 0.5 on 2 cores). The format is docs/scenario_format.md.
name: cube100
seed: 100
duration_s: 50
timeout_s: 420

agents:
  count: 100
  radius_m: 0.15
  start_center: [0, 0, 4.6]
  goal_center: [30, 0, 4.6]
  formation:
    shape: cube
    spacing_m: 1.8

world:
  map:
    kind: forest
    forest:
      region_min: [8, -10, 0]
      region_max: [22, 10, 10]
      obstacle_count: 15
      radius_m: [0.25, 0.4]
      height_m: [9, 10]
      resolution_m: 0.1
  clock:
    real_time_factor: 0.5
    tick_hz: 50

planner:
  method: flip
  max_vel: 1.8
  max_acc: 4.0

recorder:
  rate_hz: 10
