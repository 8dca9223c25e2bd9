# The network-degradation experiment at 20 agents: independent loss (`loss`) and bursty loss
# (a Gilbert-Elliott chain with the same long-run loss, mean burst 4 datagrams) by latency on every
# link, FLIP against the complete-graph Laplacian. Impairments start with the clock (discovery on
# clean links). docs/results.md.
name: network20
base: ../smoke20.yaml
axes:
  network.default:
    - {loss: 0}
    - {loss: 0.1}
    - {loss: 0.3}
    - {loss: 0.5}
    - {gilbert_elliott: {p_good_to_bad: 0.027778, p_bad_to_good: 0.25, loss_in_bad: 1}}
    - {gilbert_elliott: {p_good_to_bad: 0.107143, p_bad_to_good: 0.25, loss_in_bad: 1}}
    - {gilbert_elliott: {p_good_to_bad: 0.250000, p_bad_to_good: 0.25, loss_in_bad: 1}}
  network.default.latency_ms: [0, 200]
  planner.method: [flip, laplacian]
set:
  world.clock.real_time_factor: 4
  network.impair_from: clock_start
seeds: [1]
jobs: 2
