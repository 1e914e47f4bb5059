# expect: 6:9: inverter decorates one child node; wrap several in a sequence
tree: two_children
root:
  sequence:
    - inverter:
        - skill: wait
        - skill: wait
