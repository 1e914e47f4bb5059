# expect: 5:18: port 'grasp_point': unknown type 'vec33' (did you mean 'vec3'?)
tree: bad_port_type
ports:
  inputs:
    grasp_point: vec33
root:
  skill: wait
