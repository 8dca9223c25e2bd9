# A 4 x 4 grid of independent packet loss by latency on every link at 20 agents (smoke20), three
# seeds: 48 flights. Impairments start with the clock (discovery on clean links) and the clock runs
# at 4x real time, two flights side by side (docs/experiments.md, "Pace").
name: loss_latency20
base: ../smoke20.yaml
axes:
  network.default.loss: [0, 0.1, 0.3, 0.5]
  network.default.latency_ms: [0, 100, 200, 500]
set:
  world.clock.real_time_factor: 4
  network.impair_from: clock_start
seeds: [1, 2, 3]
jobs: 2
