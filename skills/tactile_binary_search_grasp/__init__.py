"""``tactile_binary_search_grasp``: the T-shirt paper's Algorithm 1, finding a cloth edge by touch."""

from .behaviour import TactileBinarySearchGrasp

__all__ = ["TactileBinarySearchGrasp"]
