"""Source positions and located diagnostics shared by every stage.

One `Position(file, line, col)` (1-based line and column), one located error type
(`LocatedError`) and a `Diagnostic` record for the checker's collected messages. Formatting
follows the compiler convention ``path:line:col: error: message`` followed by the source line
and a caret, so editors can jump to it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, NamedTuple

Severity = Literal["error", "warning", "note"]


class Position(NamedTuple):
    """A place in a source file; line and col are 1-based (col counts characters).

    A named tuple (immutable, compared and hashed by value) because every AST node has one:
    the parser makes one per node with `tuple.__new__(Position, (file, line, col))`, a
    single C call, and pickling them (rapidpy.cache) is as cheap as pickling a tuple."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"

    def __repr__(self) -> str:
        return f"Position(file={self.file!r}, line={self.line!r}, col={self.col!r})"


NOWHERE = Position("<unknown>", 0, 0)


class SourceCache:
    """Texts of the loaded sources, so messages can show the offending line."""

    _texts: dict[str, str] = {}

    @classmethod
    def register(cls, path: str, text: str) -> None:
        cls._texts[path] = text

    @classmethod
    def line(cls, path: str, line: int) -> str | None:
        text = cls._texts.get(path)
        if text is None:
            try:
                text = Path(path).read_text(encoding="utf-8", errors="replace")
            except OSError:
                return None
            cls._texts[path] = text
        lines = text.splitlines()
        if 1 <= line <= len(lines):
            return lines[line - 1]
        return None


@dataclass(slots=True)
class Diagnostic:
    """One message of the checker or the loader."""

    severity: Severity
    pos: Position
    message: str
    notes: list[tuple[Position, str]] = field(default_factory=list)

    def format(self, with_source: bool = True) -> str:
        return format_message(self.severity, self.pos, self.message, with_source, self.notes)

    def __str__(self) -> str:
        return self.format(with_source=False)


def format_message(
    severity: str,
    pos: Position,
    message: str,
    with_source: bool = True,
    notes: list[tuple[Position, str]] | None = None,
) -> str:
    """``path:line:col: severity: message`` plus the source line and a caret under the column."""
    out = [f"{pos}: {severity}: {message}"]
    if with_source and pos.line > 0:
        src = SourceCache.line(pos.file, pos.line)
        if src is not None:
            shown = src.expandtabs(1) if len(src) <= 200 else src[max(0, pos.col - 100) : pos.col + 100]
            caret_col = pos.col if len(src) <= 200 else min(pos.col, 100)
            out.append("    " + shown)
            out.append("    " + " " * max(0, caret_col - 1) + "^")
    for npos, ntext in notes or []:
        out.append(f"{npos}: note: {ntext}")
    return "\n".join(out)


class LocatedError(Exception):
    """An error tied to a source position (syntax errors, load errors)."""

    def __init__(self, pos: Position, message: str, severity: Severity = "error") -> None:
        super().__init__(f"{pos}: {severity}: {message}")
        self.pos = pos
        self.message = message
        self.severity = severity

    def format(self, with_source: bool = True) -> str:
        return format_message(self.severity, self.pos, self.message, with_source)


class RapidSyntaxError(LocatedError):
    """The text is not valid RAPID."""


class LoadError(Exception):
    """Loading failed with one or more diagnostics (syntax or check errors)."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        super().__init__("\n".join(str(d) for d in diagnostics))
        self.diagnostics = diagnostics
