"""Fixtures for the conformance tests: leak check, compiled peer protos, subprocess helpers."""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import peers
import pytest

ROOT = Path(__file__).resolve().parents[2]
SEAM = Path(__file__).parent / "seam.json"  # sensor-sim puts its sensor 100 mm along it


@pytest.fixture(autouse=True)
def _no_leaks(leak_check: None) -> None:
    """Every conformance test runs under the shared leak check (tests/conftest.py)."""


@pytest.fixture(scope="session")
def lt_pb(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    """Our own LTPROTOBUF messages (ltprotobuf_peer.proto), compiled now."""
    return peers.compile_proto(peers.HERE / "ltprotobuf_peer.proto", tmp_path_factory.mktemp("lt"))


@pytest.fixture(scope="session")
def egm_pb(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    """Our own EGM V1.1 subset (egm_peer.proto), compiled now."""
    return peers.compile_proto(peers.HERE / "egm_peer.proto", tmp_path_factory.mktemp("egm"))


class SensorSim:
    """`rapidpy sensor-sim` as a subprocess; `where` is its port or pty from the first line."""

    def __init__(self, protocol: str, *extra: str) -> None:
        args = [sys.executable, "-m", "rapidpy", "sensor-sim", "--protocol", protocol]
        if protocol != "rtp1":
            args += ["--port", "0"]
        self.proc = subprocess.Popen(
            [*args, "--seam", str(SEAM), *extra],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            cwd=ROOT,
        )
        assert self.proc.stdout is not None
        self.banner = self.proc.stdout.readline()
        m = re.search(r"(/dev/\S+)|:(\d+)\s*$", self.banner)
        assert m, f"no port/pty in banner {self.banner!r}: {self.proc.stderr.read()!r}"
        self.device = m.group(1)
        self.port = int(m.group(2)) if m.group(2) else 0

    def close(self) -> None:
        self.proc.terminate()
        try:
            self.proc.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.communicate()


@pytest.fixture
def sensor_sim() -> Iterator[type[SensorSim]]:
    """A factory for simulated sensors in their own process; all are stopped afterwards."""
    started: list[SensorSim] = []

    def start(protocol: str, *extra: str) -> SensorSim:
        sim = SensorSim(protocol, *extra)
        started.append(sim)
        return sim

    yield start  # type: ignore[misc]
    for sim in started:
        sim.close()
