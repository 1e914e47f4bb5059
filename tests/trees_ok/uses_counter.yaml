tree: uses_counter
blackboard: {private: 0}
root:
  sequence:
    - include: parts/counter.yaml
      name: left
      outputs: {count: "{left_count}"}
    - include: parts/counter.yaml
      name: right
      outputs: {count: "{right_count}"}
    - skill: counter
      name: as_skill
      outputs: {count: "{third}"}
    - condition: "{private} == 0 and {left_count} == 11 and {right_count} == 11 and {third} == 11"
