tree: settle_float
ports:
  inputs: {settle_s: {type: float, default: 0.1}}
  outputs: {waited_s: float}
root:
  skill: wait
  inputs: {duration_s: "{settle_s}"}
  outputs: {waited_s: "{waited_s}"}
