# expect: 5:25: input 'duration_s': '{pause s}' is not a key reference
tree: bad_ref
root:
  skill: wait
  inputs: {duration_s: "{pause s}"}
