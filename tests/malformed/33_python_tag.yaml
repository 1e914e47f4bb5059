# expect: 5:21: is not allowed (safe schema only)
tree: unsafe
root:
  skill: log
  params: {message: !!python/object/apply:os.system ["echo pwned"]}
