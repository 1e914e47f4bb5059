# expect: 5:7: required input 'value' (int) of 'increment' is not wired
tree: missing_input
root:
  sequence:
    - skill: increment
      outputs: {result: "{n}"}
