# The FLIP paper's resilience comparison: 1, 3 and 9 abnormal agents of 75 (hovering, drifting
# back through the formation, wandering), FLIP against each Laplacian baseline. e_dist is over the
# normal agents. docs/results.md.
name: resilience75
base: [bases/abnormal75_1.yaml, bases/abnormal75_3.yaml, bases/abnormal75_9.yaml]
axes:
  planner.method: [flip, laplacian, laplacian_sparse, laplacian_clique]
seeds: [1]
