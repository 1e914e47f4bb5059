# expect: 2:1: missing 'root:'
tree: rootless
description: forgot the root
