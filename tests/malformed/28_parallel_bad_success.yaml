# expect: 4:12: parallel success: is 'all' or 'one'
tree: parallel_policy
root:
  success: most
  parallel:
    - skill: wait
    - skill: wait
      name: other
