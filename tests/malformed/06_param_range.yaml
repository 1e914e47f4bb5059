# expect: 6:17: outside the range
tree: param_range
root:
  skill: wait
  params:
    duration_s: -1
