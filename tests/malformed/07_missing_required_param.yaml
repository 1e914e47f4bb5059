# expect: 5:7: needs param 'message'
tree: missing_param
root:
  sequence:
    - skill: log
      params: {level: warn}
