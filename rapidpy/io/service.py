"""The I/O service of a run: the EIO.cfg signals and the `--io` input script, for the CLI.

How a front end uses it (errors in EIO.cfg or the script are a LoadError with every
diagnostic, raised before anything runs)::

    io, signals = io_service_from_args(args, args.files)   # args.config, args.io
    program = load_program(args.files, predefined=signals)
    task = Task(program, ..., services={"io": io} if io is not None else None)
    start_io(task)                                         # task clock + the input script

The IOSystem has to be in ``task.services`` when the Task is created: the Task asks it for
the data object of every configured signal (`IOSystem.make_data`) while it creates the
program's data. Configured signals are then known to the checker without a declaration
(`predefined`); a module that declares one anyway (`VAR signaldo doGrip;`, as programs
written for offline checking do) keeps its declaration, which is bound to the configured
signal of that name and type, so such a name is left out of `predefined`.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

from rapidpy.config.cfg import CfgError
from rapidpy.diagnostics import Diagnostic, Position
from rapidpy.io.eio import EioConfig, build_io, load_eio, predefined_signals
from rapidpy.io.script import IoScript, IoScriptError, apply_script, read_script
from rapidpy.io.signals import TYPE_NAMES, IOSystem, get_io
from rapidpy.io.system_outputs import SystemOutputs

__all__ = ["IOService", "declared_signals", "io_service_from_args", "start_io"]


class IOService(IOSystem):
    """The run's IOSystem built from EIO.cfg, with the input script to start with the task.

    `eio` is the checked configuration, `diagnostics` its warnings (for the front end to
    show), `script` the parsed `--io` file or None, `system_outputs` the SYSSIG_OUT signals
    the run drives (rapidpy.io.system_outputs)."""

    def __init__(self, eio: EioConfig | None = None, script: IoScript | None = None) -> None:
        super().__init__()
        self.eio = eio
        self.script = script
        self.system_outputs = SystemOutputs(eio.system_outputs if eio is not None else [], self)
        self.diagnostics: list[Diagnostic] = list(eio.warnings) if eio is not None else []
        self._started = False

    def start(self, task: Any) -> None:
        """Run on the task clock and schedule the script's changes (once per service)."""
        if self._started:
            return
        self._started = True
        if self.script is not None:
            apply_script(task, self, self.script)
        else:
            task.services.setdefault("io", self)
            get_io(task)


def start_io(task: Any) -> None:
    """Connect the task's I/O service to the task: clock, scheduler, the input script."""
    io = task.services.get("io")
    if isinstance(io, IOService):
        io.start(task)
    elif io is not None:
        get_io(task)


def declared_signals(program_paths: Iterable[str | Path]) -> dict[str, str]:
    """{name: type name} of the signal data the program's modules declare at module level
    (files that do not parse are skipped here: loading the program reports them)."""
    from rapidpy.loader import parse_paths
    from rapidpy.syntax import ast

    paths = [p for p in program_paths if Path(p).is_file()]
    modules, _diags = parse_paths(paths)
    found: dict[str, str] = {}
    signal_types = set(TYPE_NAMES.values())
    for module in modules:
        for decl in module.decls:
            if isinstance(decl, ast.DataDecl) and decl.type.name.lower() in signal_types:
                found[decl.name.lower()] = decl.type.name.lower()
    return found


def io_service_from_args(args: Any, program_paths: Iterable[str | Path] = ()
                         ) -> tuple[IOService | None, dict[str, str]]:
    """The I/O service for `args.config` (a folder of .cfg files or an EIO.cfg; None: no
    configuration) and `args.io` (an input script or None), and the predefined signal types
    for `load_program`. None when there is nothing to configure (no EIO topic, no script).
    Raises LoadError (CfgError, IoScriptError) with file:line:col diagnostics."""
    config = getattr(args, "config", None)
    script_path = getattr(args, "io", None)
    if config is None and script_path is None:
        return None, {}
    if config is None:
        raise IoScriptError([Diagnostic("error", Position(str(script_path), 0, 0),
                                        "--io needs --config DIR with the EIO.cfg that "
                                        "defines the scripted signals")])
    if not Path(config).exists():
        raise CfgError([Diagnostic("error", Position(str(config), 0, 0),
                                   "no such configuration folder or file")])
    try:
        eio = load_eio(config)
    except OSError as exc:
        raise CfgError([Diagnostic("error", Position(str(config), 0, 0),
                                   f"cannot read the configuration: {exc}")]) from None
    if not eio.present and script_path is None:
        return None, {}
    io = IOService(eio)
    build_io(eio, io)
    if script_path is not None:
        io.script = read_script(script_path, io)
    predefined = predefined_signals(eio)
    declared = declared_signals(program_paths)
    predefined = {n: t for n, t in predefined.items() if declared.get(n.lower()) != t}
    return io, predefined

