# expect: 7:24: writes {waited_s} as float, but the tree declares port 'waited_s' as str (line 4)
tree: declared_str
ports:
  outputs: {waited_s: str}
root:
  skill: wait
  outputs: {waited_s: "{waited_s}"}
