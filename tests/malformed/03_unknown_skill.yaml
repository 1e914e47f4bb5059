# expect: 6:14: unknown skill 'wiat' (did you mean 'wait'?)
tree: typo_skill
root:
  sequence:
    - skill: wait
    - skill: wiat
