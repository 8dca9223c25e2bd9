# faults20: the smoke20 flight with three abnormal agents in the formation's way: agent 3 hovers
# in place from 6 s, agent 9 wanders around where it was at 5 s until 25 s, and agent 14 drifts
# sideways from 8 s to 20 s. The normal agents must reject them through RANSAC and fly around
# them without a collision. CI flies it. The format is docs/scenario_format.md.
name: faults20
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
  - agent: 3
    type: hover
    at_s: 6
  - agent: 9
    type: wander
    at_s: 5
    until_s: 25
    params:
      radius_m: 1.5
      speed_mps: 0.5
  - agent: 14
    type: drift
    at_s: 8
    until_s: 20
    params:
      velocity_mps: [0, 0.6, 0]
