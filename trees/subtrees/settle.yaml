tree: settle
description: Wait for a settling time and report how long it took (robot clock).
ports:
  inputs:
    settle_s: {type: float, doc: seconds to wait, default: 0.2}
  outputs:
    waited_s: {type: float, doc: robot-clock seconds waited}
root:
  skill: wait
  name: settle_wait
  inputs: {duration_s: "{settle_s}"}
  outputs: {waited_s: "{waited_s}"}
