"""Checks of a configuration folder that the readers of single topics cannot make.

`lint_config(source)` reads every .cfg of a `--config` folder (or the one file) and reports,
with file:line:col, what the controller would refuse or misread instead of letting it pass:

- a file whose header names another topic than its name (`EIO.cfg` holding `SIO:`): warning,
  the file is read as the topic its header says;
- a type no reader knows that looks like one that exists (`EIO_SIGNL:`): warning with the
  likely name (a type rapidpy does not read, like most of MOC.cfg, is fine);
- an attribute given twice, an attribute unknown for its type: the readers' warnings;
- an I/O signal named like a RAPID reserved word (`-Name "IF"`): error, no RAPID program
  could use it;
- values outside what the controller accepts: `-ext_motion_level` (0, 1 or 2; EGM manual,
  External Motion Interface Data), `-Baudrate` (the serial rates 300 .. 115200), `-DataBits`
  (7, 8), `-StopBits` (1, 2): error.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from pathlib import Path

from rapidpy.config.cfg import KNOWN_TOPICS, CfgAttr, CfgFile, read_cfg
from rapidpy.diagnostics import Diagnostic, Position

#: types the controller has, per topic, that rapidpy reads or knows by name
KNOWN_TYPES: dict[str, frozenset[str]] = {
    "EIO": frozenset({"EIO_SIGNAL", "EIO_CROSS", "EIO_ACCESS", "EIO_COMMAND_TYPE", "EIO_UNIT",
                      "EIO_UNIT_TYPE", "EIO_BUS", "EIO_SYSTEM", "SYSSIG_IN", "SYSSIG_OUT",
                      "INDUSTRIAL_NETWORK", "DEVICENET_DEVICE", "DEVICENET_INTERNAL_DEVICE",
                      "ETHERNETIP_DEVICE", "ETHERNETIP_INTERNAL_DEVICE", "PROFINET_DEVICE",
                      "PROFINET_INTERNAL_DEVICE", "PROFIBUS_DEVICE", "PROFIBUS_INTERNAL_DEVICE"}),
    "SIO": frozenset({"COM_PHY_CHANNEL", "COM_TRP", "COM_TRANS_PROTOCOL", "COM_APP"}),
    "MOC": frozenset({"EXT_MOTION_DATA", "PATH_RETURN_REGION", "ROBOT", "ARM", "JOINT",
                      "MOTION_PLANNER", "MOTION_SYSTEM", "SINGLE", "MECHANICAL_UNIT"}),
}

BAUD_RATES = (300, 600, 1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200)


def _one_of(allowed: tuple[int, ...], what: str) -> Callable[[CfgAttr], str | None]:
    def check(a: CfgAttr) -> str | None:
        v = a.value
        if isinstance(v, bool) or not isinstance(v, int) or v not in allowed:
            return f"-{a.name} {v!r}: {what}"
        return None

    return check


#: (topic, type, attribute) -> a check returning the problem (an error), or None
VALUE_RULES: dict[tuple[str, str, str], Callable[[CfgAttr], str | None]] = {
    ("MOC", "EXT_MOTION_DATA", "ext_motion_level"):
        _one_of((0, 1, 2), "the external motion interface level is 0, 1 or 2"),
    ("SIO", "COM_PHY_CHANNEL", "baudrate"):
        _one_of(BAUD_RATES, "a serial port runs at " + ", ".join(map(str, BAUD_RATES)) + " baud"),
    ("SIO", "COM_PHY_CHANNEL", "databits"): _one_of((7, 8), "data bits are 7 or 8"),
    ("SIO", "COM_PHY_CHANNEL", "stopbits"): _one_of((1, 2), "stop bits are 1 or 2"),
}


def config_files(source: str | Path) -> list[Path]:
    """The .cfg files `--config` names (a folder, a backup folder with SYSPAR/, or a file)."""
    p = Path(source)
    if not p.is_dir():
        return [p] if p.is_file() else []
    files = sorted(q for q in p.iterdir() if q.is_file() and q.suffix.lower() == ".cfg")
    if not files and (p / "SYSPAR").is_dir():
        return config_files(p / "SYSPAR")
    return files


def lint_config(source: str | Path) -> list[Diagnostic]:
    """Warnings and errors for the configuration `source` (see the module docstring).

    Errors that keep a file from being read at all are left to the topic readers."""
    out: list[Diagnostic] = []
    for path in config_files(source):
        try:
            cfg = read_cfg(path, strict=False)
        except (OSError, UnicodeError):
            continue  # the topic readers report unreadable files
        if cfg.errors:
            continue
        out += cfg.warnings
        out += lint_file(cfg, path)
    return out


def lint_file(cfg: CfgFile, path: Path) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    lines = _lines(cfg)
    stem = path.stem.upper()
    if stem in KNOWN_TOPICS and cfg.topic and cfg.topic != stem:
        out.append(Diagnostic("warning", Position(str(path), _header_line(lines), 1),
                              f"{path.name} holds topic {cfg.topic}, not {stem}: it is read "
                              f"as {cfg.topic} configuration"))
    known = KNOWN_TYPES.get(cfg.topic, frozenset())
    for type_name, instances in cfg.types.items():
        if known and type_name not in known:
            close = difflib.get_close_matches(type_name, sorted(known), n=1, cutoff=0.8)
            if close:
                out.append(Diagnostic("warning", Position(str(path), _type_line(lines, type_name), 1),
                                      f"unknown type {type_name} in topic {cfg.topic} (did you "
                                      f"mean {close[0]}?); its instances are not used"))
        for inst in instances:
            for a in inst.attrs:
                rule = VALUE_RULES.get((cfg.topic, type_name, a.name.lower()))
                problem = rule(a) if rule is not None else None
                if problem is not None:
                    out.append(Diagnostic("error", a.pos, problem))
            if cfg.topic == "EIO" and type_name == "EIO_SIGNAL":
                out += _signal_name(inst.get("Name"), inst)
    return out


def _signal_name(name: object, inst: object) -> list[Diagnostic]:
    from rapidpy.syntax.lexer_util import RESERVED

    if isinstance(name, str) and name.upper() in RESERVED:
        pos = inst.position_of("Name")  # type: ignore[attr-defined]
        return [Diagnostic("error", pos, f"signal name {name!r} is a RAPID reserved word: no "
                                         "RAPID program can use the signal")]
    return []


def _lines(cfg: CfgFile) -> list[str]:
    """The file's lines as the reader saw them (registered in SourceCache)."""
    from rapidpy.diagnostics import SourceCache

    text = SourceCache._texts.get(cfg.path)
    return text.splitlines() if text is not None else []


def _header_line(lines: list[str]) -> int:
    return next((no for no, line in enumerate(lines, start=1) if line.strip()), 1)


def _type_line(lines: list[str], type_name: str) -> int:
    for no, line in enumerate(lines, start=1):
        s = line.strip()
        if s.endswith(":") and s[:-1].strip().upper() == type_name:
            return no
    return 1
