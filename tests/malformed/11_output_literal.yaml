# expect: 7:21: output 'result' must name a blackboard key
tree: output_literal
blackboard: {n: 0}
root:
  skill: increment
  inputs: {value: "{n}"}
  outputs: {result: 5}
