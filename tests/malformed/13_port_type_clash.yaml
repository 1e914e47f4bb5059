# expect: 9:24: port type clash on /waited_s: input 'value' of 'increment' reads int, but output 'waited_s' of 'wait'
tree: clash
root:
  sequence:
    - skill: wait
      outputs: {waited_s: "{waited_s}"}
    - skill: increment
      name: count_waits
      inputs: {value: "{waited_s}"}
      outputs: {result: "{n}"}
