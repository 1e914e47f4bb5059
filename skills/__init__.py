"""Registered skills, one package per skill (``skills/<name>/``). Imported on first lookup."""
