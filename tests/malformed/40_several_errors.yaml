# expect: 7:14: unknown skill 'grasp_cloth'
# expect: 9:7: timeout needs 'seconds:'
# expect: 10:18: has no param 'duration'
tree: several
root:
  sequence:
    - skill: grasp_cloth
    - name: guard
      timeout: {skill: wait,
        params: {duration: 1}}
