# expect: 5:14: unknown name 'force_n': blackboard values are written {force_n}
tree: bare_name
blackboard: {force_n: 1.0}
root:
  condition: force_n < 3
