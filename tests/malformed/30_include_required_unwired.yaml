# expect: 4:3: required input 'count' (int) of tree 'needs_input' is not wired
tree: include_unwired
root:
  include: _parts/needs_input.yaml
