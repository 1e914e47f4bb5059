# expect: 6:17: fallback has no children
tree: empty
root:
  sequence:
    - skill: wait
    - fallback: []
