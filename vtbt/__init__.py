"""vtbt: visual-tactile behaviour trees.

Trees (YAML) -> skills -> robot interfaces -> backends; calls only flow that way.
"""

__version__ = "0.1.0"
