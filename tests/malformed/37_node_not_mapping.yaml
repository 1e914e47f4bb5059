# expect: 6:7: a node is a mapping with one of
tree: bare_string
root:
  sequence:
    - skill: wait
    - wait
