"""vtbt: visual-tactile behaviour trees.

Trees (YAML) -> skills -> robot interfaces -> backends; calls only flow that way.
"""

import os as _os

__version__ = "0.1.0"

# Headless by default: robots and CI have no display. Set MUJOCO_GL=glfw to render in a window.
_os.environ.setdefault("MUJOCO_GL", "egl")
