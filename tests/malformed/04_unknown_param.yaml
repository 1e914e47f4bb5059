# expect: 5:12: has no param 'duraton_s' (did you mean 'duration_s'?)
tree: typo_param
root:
  skill: wait
  params: {duraton_s: 1.0}
