# expect: 5:3: include cycle: tests/malformed/16_include_cycle_a.yaml -> tests/malformed/16_include_cycle_b.yaml -> tests/malformed/16_include_cycle_a.yaml
tree: cycle_a
ports: {outputs: {done: bool}}
root:
  include: 16_include_cycle_b.yaml
