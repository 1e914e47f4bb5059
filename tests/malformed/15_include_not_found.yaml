# expect: 5:16: include 'subtrees/nope.yaml' not found
tree: missing_include
root:
  sequence:
    - include: subtrees/nope.yaml
