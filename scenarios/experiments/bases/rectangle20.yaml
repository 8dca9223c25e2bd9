# rectangle20: the FLIP paper's elongated rectangle, 13.5 m x 1.5 m with 10 agents along each
# long edge (1.5 m apart), the long side across the flight, 30 m through empty space
# (scenarios/experiments/rectangle.yaml adds a forest). The format is docs/scenario_format.md.
name: rectangle20
seed: 13
duration_s: 60
timeout_s: 420

agents:
  count: 20
  radius_m: 0.15
  start_center: [0, 0, 2.5]
  goal_center: [30, 0, 2.5]
  formation:
    shape: explicit
    points: [[-0.75, -6.75, 0], [-0.75, -5.25, 0], [-0.75, -3.75, 0], [-0.75, -2.25, 0], [-0.75, -0.75, 0], [-0.75, 0.75, 0], [-0.75, 2.25, 0], [-0.75, 3.75, 0], [-0.75, 5.25, 0], [-0.75, 6.75, 0], [0.75, -6.75, 0], [0.75, -5.25, 0], [0.75, -3.75, 0], [0.75, -2.25, 0], [0.75, -0.75, 0], [0.75, 0.75, 0], [0.75, 2.25, 0], [0.75, 3.75, 0], [0.75, 5.25, 0], [0.75, 6.75, 0]]

world:
  map:
    kind: empty
  clock: {real_time_factor: 1.0, tick_hz: 50}

planner: {method: flip, max_vel: 1.8, max_acc: 4.0}

recorder: {rate_hz: 10}
