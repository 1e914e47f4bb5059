# expect: 4:3: unknown node type 'sequense' (did you mean 'sequence'?)
tree: typo_kind
root:
  sequense:
    - skill: wait
