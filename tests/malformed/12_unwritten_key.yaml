# expect: 6:19: reads {force_n} (blackboard /force_n) but nothing writes it
tree: unwritten
root:
  sequence:
    - skill: wait
    - condition: "{force_n} < 5"
