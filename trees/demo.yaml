tree: demo
description: >
  The tree machinery on the MuJoCo clock: a step that times out, a fallback to a subtree
  with remapped ports, and a condition on what the subtree wrote.
tick_hz: 50
blackboard: {settle_s: 0.5}
root:
  name: main
  sequence:
    - name: quick_or_patient
      fallback:
        - name: too_slow
          timeout: {skill: wait, params: {duration_s: 2.0}}
          seconds: 0.4
        - include: subtrees/settle.yaml
          name: settle
          inputs: {settle_s: "{settle_s}"}
          outputs: {waited_s: "{waited_s}"}
    - condition: "{waited_s} >= {settle_s} and {waited_s} < {settle_s} + 0.05"
      name: settled_long_enough
