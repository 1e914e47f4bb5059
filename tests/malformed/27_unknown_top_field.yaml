# expect: 3:1: unknown top-level field 'roots' (did you mean 'root'?)
tree: top_typo
roots:
  skill: wait
root:
  skill: wait
