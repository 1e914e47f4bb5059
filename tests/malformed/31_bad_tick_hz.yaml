# expect: 2:10: tick_hz must be a number > 0
tick_hz: 0
tree: bad_rate
root:
  skill: wait
