# expect: 7:1: YAML syntax
tree: broken
root:
  sequence:
    - skill: wait
  params: [1, 2
