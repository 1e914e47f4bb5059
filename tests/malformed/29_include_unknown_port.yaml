# expect: 6:20: tree 'settle_float' has no input port 'settle' (did you mean 'settle_s'?)
tree: include_port
root:
  include: _parts/settle_float.yaml
  name: settle
  inputs: {settle: 0.3}
