# expect: 6:26: 'result' is an output port of 'increment'; put it under outputs:
tree: wrong_direction
blackboard: {n: 0}
root:
  skill: increment
  inputs: {value: "{n}", result: "{n}"}
