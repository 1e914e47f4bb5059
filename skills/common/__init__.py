"""Pieces shared by skills (no skill registered here)."""
