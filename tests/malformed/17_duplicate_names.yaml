# expect: 8:13: duplicate node name 'pause' (also at line 6)
tree: dup_names
root:
  sequence:
    - skill: wait
      name: pause
    - skill: wait
      name: pause
