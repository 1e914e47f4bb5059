# expect: 5:19: input 'value' expects int
tree: literal_type
root:
  skill: increment
  inputs: {value: three}
  outputs: {result: "{n}"}
