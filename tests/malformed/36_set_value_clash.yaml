# expect: 7:29: input 'duration_s' of 'wait' reads /pause_s as float, but set: at line 5 sets it to 'soon'
tree: set_clash
root:
  sequence:
    - set: {pause_s: soon}
    - skill: wait
      inputs: {duration_s: "{pause_s}"}
