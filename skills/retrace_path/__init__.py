"""``retrace_path``: walk a recorded in-plane trajectory backwards, to where it began."""

from .behaviour import RetracePath

__all__ = ["RetracePath"]
