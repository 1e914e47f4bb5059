# expect: 5:7: retry needs 'attempts:'
tree: retry_missing
root:
  sequence:
    - retry: {skill: wait}
