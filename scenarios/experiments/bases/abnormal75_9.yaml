# abnormal75_9: 75 agents in a cube formation (5 x 5 x 3, 1.8 m) through a forest, 9 of
# them abnormal from 3 s (hovering in the middle of the formation, drifting back through it at
# 0.3 m/s, wandering 1.5 m around where they were): the paper's resilience comparison. No two
# abnormal agents can meet, so a collision is always a planner's. Clock at 0.6 of real time on
# 2 cores. The format is docs/scenario_format.md.
name: abnormal75_9
seed: 75
duration_s: 70
timeout_s: 600

agents:
  count: 75
  radius_m: 0.15
  start_center: [0, 0, 4.6]
  goal_center: [30, 0, 4.6]
  formation: {shape: cube, spacing_m: 1.8}

world:
  map:
    kind: forest
    forest:
      region_min: [8, -10, 0]
      region_max: [22, 10, 10]
      obstacle_count: 14
      radius_m: [0.25, 0.4]
      height_m: [9, 10]
      resolution_m: 0.1
  clock: {real_time_factor: 0.6, tick_hz: 25}

planner: {method: flip, max_vel: 1.8, max_acc: 4.0}

faults:
  - {agent: 9, type: hover, at_s: 3}
  - {agent: 7, type: drift, at_s: 3, params: {velocity_mps: [-0.3, 0, 0]}}
  - {agent: 18, type: wander, at_s: 3, params: {radius_m: 1.5, speed_mps: 0.5}}
  - {agent: 33, type: hover, at_s: 3}
  - {agent: 59, type: drift, at_s: 3, params: {velocity_mps: [-0.3, 0, 0]}}
  - {agent: 66, type: wander, at_s: 3, params: {radius_m: 1.5, speed_mps: 0.5}}
  - {agent: 48, type: hover, at_s: 3}
  - {agent: 36, type: drift, at_s: 3, params: {velocity_mps: [-0.3, 0, 0]}}
  - {agent: 74, type: wander, at_s: 3, params: {radius_m: 1.5, speed_mps: 0.5}}

recorder: {rate_hz: 10}
