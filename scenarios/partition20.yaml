# 20 agents through the smoke forest while the network is split in half: from 8 s to 13 s every
# datagram between agents 0-9 and agents 10-19 is lost (both ways, discovery traffic included).
# Each half keeps flying on what it last heard of the other; the formation re-converges after the
# partition. docs/resilience.md has the numbers.
name: partition20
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

network:
  partitions:
    - {groups: [["0-9"], ["10-19"]], from_s: 8, until_s: 13}
