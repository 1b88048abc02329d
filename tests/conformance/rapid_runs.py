"""Running a RAPID program through `rapidpy run` with an SIO.cfg of ABB's format (the
conformance tests against independent peers). A module of its own, not conftest: a test imports
it by name, and several test folders have a conftest."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def run_rapid(tmp: Path, program: str, sio: str, *extra: str) -> subprocess.CompletedProcess:
    """`rapidpy run prog.mod --config DIR` in a subprocess; SIO.cfg in ABB's format."""
    cfg = tmp / "cfg"
    cfg.mkdir(exist_ok=True)
    (cfg / "SIO.cfg").write_text(sio)
    mod = tmp / "prog.mod"
    mod.write_text(program)
    return subprocess.run(
        [sys.executable, "-m", "rapidpy", "run", str(mod), "--config", str(cfg), "--no-persist",
         *extra],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )


def sio_tcp(name: str, kind: str, port: int) -> str:
    """A COM_TRP entry for an Ethernet sensor on 127.0.0.1, as the controller writes it."""
    return (
        "SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n\n"
        f'      -Name "{name}" -Type "{kind}" -PhyChannel ""\\\n'
        f'      -RemoteAdress "127.0.0.1" -RemotePortNumber {port}\n'
    )


def sio_rtp1(name: str) -> str:
    """An RTP1 sensor on serial channel COM1 (§3.2.2)."""
    return (
        "SIO:CFG_1.0:6:1::\n#\nCOM_PHY_CHANNEL:\n\n"
        '      -Name "COM1" -Connector "COM1" -Baudrate 9600\n#\nCOM_TRP:\n\n'
        f'      -Name "{name}" -Type "RTP1" -PhyChannel "COM1"\n'
    )
