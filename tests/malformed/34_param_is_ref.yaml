# expect: 6:25: param 'duration_s' is fixed at load time; blackboard values go through inputs:
tree: param_ref
blackboard: {d: 1.0}
root:
  skill: wait
  params: {duration_s: "{d}"}
