# expect: 10:24: port type clash on /settled: input 'value' of 'increment' reads int, but output 'waited_s' of tree 'settle_float'
tree: clash_subtree
root:
  sequence:
    - include: _parts/settle_float.yaml
      name: settle
      outputs: {waited_s: "{settled}"}
    - skill: increment
      name: count
      inputs: {value: "{settled}"}
      outputs: {result: "{n}"}
