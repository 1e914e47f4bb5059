# expect: 6:7: one node per mapping: found both 'skill' and 'sequence'
tree: two_kinds
root:
  sequence:
    - skill: wait
      sequence: []
