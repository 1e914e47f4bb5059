# expect: 5:3: include cycle: tests/malformed/16_include_cycle_b.yaml -> tests/malformed/16_include_cycle_a.yaml -> tests/malformed/16_include_cycle_b.yaml
tree: cycle_b
ports: {outputs: {done: bool}}
root:
  include: 16_include_cycle_a.yaml
