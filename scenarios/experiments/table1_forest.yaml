# The FLIP paper's Table I: a cube formation through a forest at 20, 40, 60, 80 and 100 agents,
# FLIP against the Laplacian baselines (docs/results.md). The bases run their clocks at 1.0 (20,
# 40), 0.7 (60) and 0.5 (80, 100) of real time on 2 cores; planning time is wall time.
name: table1_forest
base: [../smoke20.yaml, ../cube40.yaml, ../cube60.yaml, ../cube80.yaml, ../cube100.yaml]
axes:
  planner.method: [flip, laplacian, laplacian_sparse]
seeds: [1, 2, 3]
