# 20 agents through the smoke forest while the launcher kills and restarts the run's services: the
# recorder is SIGKILLed at 10 s and started again at 16 s (it appends to the run's files and takes
# up their statistics); the world at 20 s and again at 24 s (meanwhile the agents keep time on
# their own clocks and fly on; the new world takes up its checkpoint, world_state.json).
# docs/resilience.md has the numbers.
name: restarts20
seed: 20
duration_s: 45
timeout_s: 240

agents:
  count: 20
  radius_m: 0.15
  start_center: [0, 0, 2.5]
  goal_center: [30, 0, 2.5]
  formation:
    shape: cube
    spacing_m: 1.8

world:
  map:
    kind: forest
    forest:
      region_min: [8, -6, 0]
      region_max: [22, 6, 6]
      obstacle_count: 10
      radius_m: [0.25, 0.4]
      height_m: [5, 6]
      resolution_m: 0.1
  clock:
    real_time_factor: 1.0
    tick_hz: 50

planner:
  method: flip
  max_vel: 1.8
  max_acc: 4.0

recorder:
  rate_hz: 10

faults:
  - {process: recorder, type: kill, at_s: 10, until_s: 16}
  - {process: world, type: kill, at_s: 20, until_s: 24}
