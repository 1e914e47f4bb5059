"""Behaviour-tree layer: skills, ports, the YAML loader and the node set, all over py_trees."""
