# expect: 7:24: condition: unexpected '>'
tree: bad_condition
blackboard: {x: 1}
root:
  sequence:
    - skill: wait
    - condition: "{x} >> 3"
