"""Errors a user sees: every one names where the problem is (file:line:column and node path)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in a tree file, positioned for an editor (1-based line and column)."""

    file: str
    line: int
    column: int
    message: str
    node: str = ""  # node path, e.g. "hang_tshirt/main/grasp"

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.column}"
        node = f" [{self.node}]" if self.node else ""
        return f"{where}: error{node}: {self.message}"


class VtbtError(Exception):
    """A problem the user can fix; the CLI prints it without a traceback."""


class TreeLoadError(VtbtError):
    """A tree failed validation; carries every diagnostic, not just the first."""

    def __init__(self, diagnostics: list[Diagnostic]):
        self.diagnostics = sorted(set(diagnostics), key=lambda d: (d.file, d.line, d.column, d.message))
        super().__init__("\n".join(str(d) for d in self.diagnostics))


class PortError(VtbtError):
    """A skill read an input that has no value yet, or wrote a value of the wrong type."""
