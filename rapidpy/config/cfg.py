"""ABB controller configuration files (.cfg): reader and writer.

The format, as RobotStudio and the controller write it (SYSPAR/SIO.cfg, EIO.cfg, MOC.cfg ...)::

    SIO:CFG_1.0:6:1::                          header: topic, format, RobotWare major:minor
    #                                          a lone '#' separates type blocks
    COM_TRP:                                   a type (the "Transmission Protocol" type)

          -Name "UCdevice" -Type "UDPUC" -PhyChannel ""\\
          -RemoteAdress "192.168.10.20" -RemotePortNumber 6510

          -Name "TCPIP1" -Type "TCP/IP" -PhyChannel ""

- One instance is one logical line: a trailing backslash (outside quotes) continues it on the
  next line. Blank lines separate instances and are otherwise ignored.
- Attributes are `-Name value`, `-Name "quoted value"` or a bare flag `-Name` (value True).
  Attribute names start with a letter; `-5` or `-7.4E-06` after a name is a (negative) value.
  Names are case-insensitive (MOC.cfg writes `-name`, SIO.cfg `-Name`).
- `# text` is a comment line. A type line may also come without the preceding '#'.
- Unquoted values become int or float when they look like numbers, else stay strings.

Errors (bad header, attribute before any type, text that is no attribute, unterminated quote,
continuation at end of file) are collected as Diagnostics with file:line:col; `strict`
readers raise `CfgError` with all of them. Attributes unknown for a type listed in
`KNOWN_ATTRIBUTES` are kept and reported as warnings.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from rapidpy.diagnostics import Diagnostic, LoadError, Position, SourceCache

__all__ = [
    "CfgAttr",
    "CfgError",
    "CfgFile",
    "CfgInstance",
    "Config",
    "KNOWN_ATTRIBUTES",
    "KNOWN_TOPICS",
    "Value",
    "format_cfg",
    "load_config_dir",
    "parse_cfg",
    "read_cfg",
    "write_cfg",
]

Value = str | int | float | bool

KNOWN_TOPICS = {"EIO", "MOC", "SIO", "PROC", "SYS", "MMC"}
#: Topics some rapidpy module interprets. A folder's files of other topics (MMC.cfg holds
#: FlexPendant settings, partly in a syntax of its own) are left out by `load_config_dir`.
READ_TOPICS = {"EIO", "MOC", "SIO", "PROC", "SYS"}

# Attributes rapidpy reads, per (topic, type); other attributes of these types are warned about.
# Only types some rapidpy module interprets belong here (a module reading another type adds it).
KNOWN_ATTRIBUTES: dict[tuple[str, str], frozenset[str]] = {
    ("SIO", "COM_TRP"): frozenset(
        {"name", "type", "phychannel", "remoteadress", "remoteaddress", "remoteportnumber",
         "localportnumber"}),
    ("SIO", "COM_TRANS_PROTOCOL"): frozenset(
        {"name", "type", "phychannel", "remoteadress", "remoteaddress", "remoteportnumber",
         "localportnumber"}),
    ("SIO", "COM_PHY_CHANNEL"): frozenset(
        {"name", "connector", "baudrate", "parity", "databits", "stopbits", "flowcontrol",
         "duplex"}),
}

_HEADER = re.compile(r"^(?P<topic>[A-Za-z_][A-Za-z0-9_]*):(?P<fmt>CFG_\d+\.\d+)(?P<rest>(:[^:]*)*)$")
_TYPE = re.compile(r"^(?P<type>[A-Za-z_][A-Za-z0-9_]*):\s*$")
_ATTR_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*")
_INT = re.compile(r"^[+-]?\d+$")
_FLOAT = re.compile(r"^[+-]?(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?$")


class CfgError(LoadError):
    """One or more .cfg files could not be read; `.diagnostics` has every message."""


@dataclass(slots=True)
class CfgAttr:
    """One `-Name value` of an instance, with where it was written."""

    name: str
    value: Value
    quoted: bool
    pos: Position


@dataclass(slots=True)
class CfgInstance:
    """One instance of a type; attribute access is case-insensitive."""

    type_name: str
    attrs: list[CfgAttr]
    pos: Position

    def _find(self, name: str) -> CfgAttr | None:
        key = name.lower()
        for a in reversed(self.attrs):  # the last one given wins
            if a.name.lower() == key:
                return a
        return None

    def get(self, name: str, default: Value | None = None) -> Value | None:
        a = self._find(name)
        return default if a is None else a.value

    def attr(self, name: str) -> CfgAttr | None:
        """The attribute record (value and position) or None."""
        return self._find(name)

    def position_of(self, name: str) -> Position:
        """Where attribute `name` is written, else where the instance starts."""
        a = self._find(name)
        return self.pos if a is None else a.pos

    def __getitem__(self, name: str) -> Value:
        a = self._find(name)
        if a is None:
            raise KeyError(name)
        return a.value

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and self._find(name) is not None

    @property
    def name(self) -> str | None:
        v = self.get("Name")
        return None if v is None else str(v)

    def as_dict(self) -> dict[str, Value]:
        return {a.name: a.value for a in self.attrs}


@dataclass(slots=True)
class CfgFile:
    """One parsed .cfg file: topic, header fields and instances per type (in file order)."""

    path: str
    topic: str
    header: str
    types: dict[str, list[CfgInstance]] = field(default_factory=dict)
    diagnostics: list[Diagnostic] = field(default_factory=list)

    def instances(self, type_name: str) -> list[CfgInstance]:
        return self.types.get(type_name.upper(), [])

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "warning"]


# -- reading -----------------------------------------------------------------------------------


def _logical_lines(lines: list[str], path: str, diags: list[Diagnostic]
                   ) -> Iterator[list[tuple[int, str]]]:
    """Group physical lines into logical ones: [(line number, text without the backslash)]."""
    group: list[tuple[int, str]] = []
    quotes = 0  # quotes in the group so far (a running count: linear in the line count)
    for no, raw in enumerate(lines, start=1):
        text = raw.rstrip("\r\n")
        stripped = text.rstrip()
        line_quotes = stripped.count('"')
        if stripped.endswith("\\") and (quotes + line_quotes) % 2 == 0:  # outside quotes
            group.append((no, stripped[:-1]))
            quotes += stripped[:-1].count('"')
            continue
        group.append((no, text))
        yield group
        group = []
        quotes = 0
    if group:
        diags.append(Diagnostic("error", Position(path, group[-1][0], len(group[-1][1]) + 1),
                                "line continued with '\\' but the file ends"))
        yield group


def _convert(token: str) -> Value:
    if _INT.match(token):
        return int(token)
    if _FLOAT.match(token):
        return float(token)
    return token


def _parse_instance(group: list[tuple[int, str]], path: str, diags: list[Diagnostic]
                    ) -> list[CfgAttr] | None:
    """The attributes of one logical line; None (and a diagnostic) when it is malformed."""
    chars: list[tuple[str, int, int]] = []  # (char, line, col)
    for no, text in group:
        chars.extend((ch, no, col) for col, ch in enumerate(text, start=1))
        chars.append((" ", no, len(text) + 1))
    attrs: list[CfgAttr] = []
    i, n = 0, len(chars)

    def err(k: int, msg: str) -> None:
        ch = chars[min(k, n - 1)]
        diags.append(Diagnostic("error", Position(path, ch[1], ch[2]), msg))

    def skip_ws(k: int) -> int:
        while k < n and chars[k][0] in " \t":
            k += 1
        return k

    i = skip_ws(i)
    while i < n:
        if chars[i][0] != "-":
            err(i, f"expected an attribute like '-Name \"value\"', found {_snippet(chars, i)!r}")
            return None
        start = i
        m = _ATTR_NAME.match("".join(c[0] for c in chars[i + 1 : i + 80]))
        if not m:
            err(i, f"'-' must be followed by an attribute name, found {_snippet(chars, i)!r}")
            return None
        name = m.group(0)
        i = skip_ws(i + 1 + len(name))
        pos = Position(path, chars[start][1], chars[start][2])
        if i < n and chars[i][0] == '"':
            j = i + 1
            while j < n and chars[j][0] != '"':
                j += 1
            if j >= n:
                err(i, f"unterminated quoted value of -{name}")
                return None
            value = "".join(c[0] for c in chars[i + 1 : j])
            attrs.append(CfgAttr(name, value, True, pos))
            i = skip_ws(j + 1)
        elif i < n and not (chars[i][0] == "-" and i + 1 < n and _ATTR_NAME.match(chars[i + 1][0])):
            j = i
            while j < n and chars[j][0] not in " \t":
                j += 1
            attrs.append(CfgAttr(name, _convert("".join(c[0] for c in chars[i:j])), False, pos))
            i = skip_ws(j)
        else:
            attrs.append(CfgAttr(name, True, False, pos))
    return attrs


def _snippet(chars: list[tuple[str, int, int]], i: int) -> str:
    return "".join(c[0] for c in chars[i : i + 20]).strip()


#: the first line of a RAPID module (given where a .cfg file belongs)
_RAPID_START = re.compile(r"(?:%%%|MODULE\s)", re.IGNORECASE)


def parse_cfg(text: str, path: str = "<string>", *, strict: bool = True) -> CfgFile:
    """Parse .cfg text; with `strict`, raise CfgError when there is any error."""
    SourceCache.register(path, text)
    diags: list[Diagnostic] = []
    lines = text.splitlines(keepends=True)
    first = next((k for k, ln in enumerate(lines) if ln.strip()), None)
    cfg = CfgFile(path, "", "", diagnostics=diags)
    if first is None:
        diags.append(Diagnostic("error", Position(path, 1, 1), "empty file: expected a header "
                                "like 'SIO:CFG_1.0:6:1::'"))
        return _finish(cfg, strict)
    head = lines[first].strip()
    m = _HEADER.match(head)
    if not m:
        what = ("a RAPID module, not a configuration file (--config takes a folder of .cfg "
                "files or one .cfg file): " if _RAPID_START.match(head) else "")
        diags.append(Diagnostic("error", Position(path, first + 1, 1),
                                f"{what}expected a header like 'SIO:CFG_1.0:6:1::', found "
                                f"{head[:40]!r}"))
        return _finish(cfg, strict)
    cfg.topic, cfg.header = m.group("topic").upper(), head
    if cfg.topic not in KNOWN_TOPICS:
        diags.append(Diagnostic("warning", Position(path, first + 1, 1),
                                f"unknown topic {m.group('topic')!r} (known: "
                                f"{', '.join(sorted(KNOWN_TOPICS))})"))
    body = [""] * (first + 1) + lines[first + 1 :]  # keep line numbers
    current: str | None = None
    for group in _logical_lines(body, path, diags):
        no, text = group[0]
        if no <= first + 1:
            continue
        s = text.strip()
        if not s and len(group) == 1:
            continue
        if s.startswith("#"):
            continue  # block separator or comment
        tm = _TYPE.match(s)
        if tm and len(group) == 1:
            current = tm.group("type").upper()
            cfg.types.setdefault(current, [])
            continue
        col = len(text) - len(text.lstrip()) + 1
        if _ATTR_NAME.fullmatch(s):
            diags.append(Diagnostic("error", Position(path, no, col),
                                    f"a type line needs a trailing ':' ({s}:)"))
            continue
        if current is None:
            diags.append(Diagnostic("error", Position(path, no, col),
                                    "attribute line before any type line (like 'COM_TRP:')"))
            continue
        attrs = _parse_instance(group, path, diags)
        if attrs is None:
            continue
        inst = CfgInstance(current, attrs, Position(path, no, col))
        _check_instance(cfg, inst, diags)
        cfg.types[current].append(inst)
    return _finish(cfg, strict)


def _check_instance(cfg: CfgFile, inst: CfgInstance, diags: list[Diagnostic]) -> None:
    seen: dict[str, CfgAttr] = {}
    known = KNOWN_ATTRIBUTES.get((cfg.topic, inst.type_name))
    for a in inst.attrs:
        key = a.name.lower()
        if key in seen:
            diags.append(Diagnostic("warning", a.pos, f"-{a.name} given twice; the last one wins",
                                    [(seen[key].pos, "first given here")]))
        seen[key] = a
        if known is not None and key not in known:
            diags.append(Diagnostic("warning", a.pos, f"unknown attribute -{a.name} of "
                                    f"{inst.type_name} (kept, not used)"))


def _finish(cfg: CfgFile, strict: bool) -> CfgFile:
    if strict and cfg.errors:
        raise CfgError(cfg.errors)
    return cfg


def read_cfg(path: str | Path, *, strict: bool = True) -> CfgFile:
    """Read one .cfg file (ABB writes them in Latin-1 / ASCII; UTF-8 is accepted too)."""
    data = Path(path).read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    return parse_cfg(text.lstrip("\ufeff"), str(path), strict=strict)


# -- a folder of files -------------------------------------------------------------------------


@dataclass(slots=True)
class Config:
    """Every .cfg of a folder: topic -> type -> instances (files of one topic are merged)."""

    files: list[CfgFile] = field(default_factory=list)

    def topic(self, topic: str) -> dict[str, list[CfgInstance]]:
        merged: dict[str, list[CfgInstance]] = {}
        for f in self.files:
            if f.topic == topic.upper():
                for t, insts in f.types.items():
                    merged.setdefault(t, []).extend(insts)
        return merged

    def instances(self, topic: str, type_name: str) -> list[CfgInstance]:
        return self.topic(topic).get(type_name.upper(), [])

    def __getitem__(self, topic: str) -> dict[str, list[CfgInstance]]:
        return self.topic(topic)

    @property
    def topics(self) -> list[str]:
        return sorted({f.topic for f in self.files})

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return [d for f in self.files for d in f.diagnostics]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "warning"]


def load_config_dir(directory: str | Path, *, strict: bool = True) -> Config:
    """Load all *.cfg files of a folder (sorted by name); CfgError lists every error found."""
    paths = sorted(p for p in Path(directory).iterdir() if p.is_file() and p.suffix.lower() == ".cfg")
    files = [read_cfg(p, strict=False) for p in paths]
    cfg = Config([f for f in files if f.topic in READ_TOPICS or not f.topic])
    errors = [d for d in cfg.diagnostics if d.severity == "error"]
    if strict and errors:
        raise CfgError(errors)
    return cfg


# -- writing -----------------------------------------------------------------------------------


def _format_value(a: CfgAttr) -> str:
    if a.value is True and not a.quoted:
        return f"-{a.name} "
    if a.quoted or isinstance(a.value, str) and (not a.value or any(c in a.value for c in ' "\t')):
        return f'-{a.name} "{a.value}"'
    v = a.value
    if isinstance(v, float):
        text = repr(v)
        v = text[:-2] if text.endswith(".0") else text
    return f"-{a.name} {v}"


def format_cfg(cfg: CfgFile, width: int = 80) -> str:
    """The file's text in the controller's own layout (6-space indent, wrapped with '\\')."""
    out = [cfg.header or f"{cfg.topic}:CFG_1.0:6:1::"]
    indent = " " * 6
    for type_name, insts in cfg.types.items():
        out += ["#", f"{type_name}:"]
        for inst in insts:
            out.append("")
            line = indent
            for a in inst.attrs:
                piece = _format_value(a)  # a flag ends with a space, as ABB writes it
                if line == indent:
                    line += piece
                elif len(line) + 1 + len(piece) > width:
                    out.append(line + "\\")
                    line = indent + piece
                else:
                    line += " " + piece
            out.append(line)
    return "\n".join(out) + "\n"


def write_cfg(path: str | Path, cfg: CfgFile) -> None:
    Path(path).write_text(format_cfg(cfg), encoding="latin-1", newline="\n")
