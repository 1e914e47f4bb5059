# expect: 7:16: timeout seconds: expects float
tree: timeout_bad
root:
  sequence:
    - name: guarded
      timeout: {skill: wait}
      seconds: soon
