tree: needs_input
ports:
  inputs: {count: int}
  outputs: {next: int}
root:
  skill: increment
  inputs: {value: "{count}"}
  outputs: {result: "{next}"}
