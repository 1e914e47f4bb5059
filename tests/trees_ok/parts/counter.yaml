tree: counter
description: counts in a private key and exposes the count through a port
ports:
  inputs:
    step: {type: int, default: 1}
  outputs:
    count: int
blackboard: {private: 10}
root:
  sequence:
    - skill: increment
      name: bump_private
      inputs: {value: "{private}"}
      outputs: {result: "{private}"}
    - skill: copy_value
      inputs: {source: "{private}"}
      outputs: {target: "{count}"}
