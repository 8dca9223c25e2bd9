# 20 agents through the smoke forest while the launcher kills and starts agent processes:
# 10 % of the swarm (agents 3 and 11) is SIGKILLed at 8 s, agent 3 is started again at 13 s
# (a restart: it takes its body's position from the ground truth and rejoins), and agent 16 joins
# late, at 6 s, from its start position. The bodies of killed agents keep flying their last
# committed trajectory (what the others hold of them). restarts20.yaml restarts the world and the
# recorder instead.
# docs/resilience.md has the numbers.
name: process_faults20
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
  - {agent: 3, type: kill, at_s: 8, until_s: 13}
  - {agent: 11, type: kill, at_s: 8}
  - {agent: 16, type: late_join, at_s: 6}
