# expect: 6:3: duplicate key 'params' (first at line 5)
tree: dup_key
root:
  skill: wait
  params: {duration_s: 1.0}
  params: {duration_s: 2.0}
