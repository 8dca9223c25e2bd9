# The FLIP paper's 120-agent rocket through obstacles (paper: 0.09 s mean planning time, e_dist
# 0.683). docs/results.md.
name: rocket120
base: bases/rocket120.yaml
axes:
  planner.method: [flip]
seeds: [1]
