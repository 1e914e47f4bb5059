# expect: 6:26: has no input port 'valu' (did you mean 'value'?)
tree: typo_port
blackboard: {n: 0}
root:
  skill: increment
  inputs: {value: "{n}", valu: "{n}"}
