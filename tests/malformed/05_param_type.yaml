# expect: 6:18: param 'duration_s' expects float
tree: param_type
root:
  skill: wait
  params:
    duration_s: "a while"
