"""The RAPID level: `rapidpy run prog.mod --config DIR` against our peers on 127.0.0.1/pty.

SenDevice / ReadVar / WriteVar (facts: Sensor Interface signatures); each status of §9.2.2
must reach the program's ERROR handler as the RAPID error facts/protocols.md names.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

import peers
from rapid_runs import run_rapid, sio_rtp1, sio_tcp
from test_conf_ltapp_client import STATUS_ERRORS, seam_model

ERRORS = list(STATUS_ERRORS.values()) + ["SEN_TIMEOUT"]


def program(device: str, reads: list[str], writes: list[str]) -> str:
    """A program that reads/writes each item once; errors print their name and go on."""
    body = [f'    TPWrite "{v} " \\Num:=ReadVar(dev, {v});' for v in reads]
    body += [f"    WriteVar dev, {v}, {n};" for v, n in (w.split("=") for w in writes)]
    handler = "\n".join(
        f'    {"IF" if i == 0 else "ELSEIF"} ERRNO = {e} THEN\n      TPWrite "error {e}";'
        for i, e in enumerate(ERRORS))
    return (
        "MODULE conf\n"
        f'  CONST string dev := "{device}";\n'
        "  PROC main()\n"
        "    SenDevice dev;\n"
        + "\n".join(body) + "\n"
        '    TPWrite "done";\n'
        "  ERROR\n"
        f"{handler}\n    ENDIF\n    TRYNEXT;\n"
        "  ENDPROC\n"
        "ENDMODULE\n"
    )


# variables 100.. each answer with one status: ReadVar in RAPID meets every code once
STATUS_VARS = {100 + i: s for i, s in enumerate(sorted(STATUS_ERRORS))}


def test_rapid_ltapptcp_values_and_every_status(tmp_path: Path) -> None:
    model = seam_model()
    model.values[11] = 7
    for var, status in STATUS_VARS.items():
        model.values[var] = 0
        model.status[var] = status
    reads = ["LTAPP__VERSION", "LTAPP__Y", "LTAPP__Z", "LTAPP__GAP"] + [str(v) for v in STATUS_VARS]
    with peers.LtappTcpPeer(model.handle) as peer:
        res = run_rapid(tmp_path, program("laser3:", reads, ["LTAPP__JOINT_NO=3"]),
                        sio_tcp("laser3:", "LTAPPTCP", peer.port))
    out = res.stdout.splitlines()
    assert res.returncode == 0, res.stderr
    assert out[:4] == ["LTAPP__VERSION 259", "LTAPP__Y 32", "LTAPP__Z -10", "LTAPP__GAP 7"]
    assert out[4:-1] == [f"error {STATUS_ERRORS[s]}" for s in STATUS_VARS.values()]
    assert out[-1] == "done"
    assert model.values[16] == 3
    assert peers.ltapptcp_frame(bytes.fromhex("02 00 0001 0010 0003")) in peer.frames


def test_rapid_silent_sensor_is_sen_timeout(tmp_path: Path) -> None:
    model = seam_model()
    model.silent = True
    with peers.LtappTcpPeer(model.handle) as peer:
        res = run_rapid(tmp_path, program("laser3:", ["LTAPP__Y"], []),
                        sio_tcp("laser3:", "LTAPPTCP", peer.port))
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines()[0] == "error SEN_TIMEOUT"


def test_rapid_rtp1_over_a_pty(tmp_path: Path) -> None:
    model = seam_model()
    model.status[11] = -7
    with peers.Rtp1Peer(model.handle) as peer:
        res = run_rapid(tmp_path, program("laser1:", ["LTAPP__Y", "LTAPP__Z", "LTAPP__GAP"],
                                          ["LTAPP__LASER_OFF=0"]),
                        sio_rtp1("laser1:"), "--serial", f"COM1={peer.device}")
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines() == ["LTAPP__Y 32", "LTAPP__Z -10", "error SEN_TEMP", "done"]
    assert model.values[7] == 0
    assert any(m == bytes.fromhex("02 00 0001 0007 0000") for _, m in peer.telegrams)


def test_rapid_ltprotobuf(tmp_path: Path, lt_pb: ModuleType) -> None:
    model = peers.LtProtobufModel(lt_pb, {"Version": 259, "YCoord": 32, "ZCoord": -10,
                                          "YRotation": -15, "JointNumber": 0, "Gap": 0})
    model.status["Gap"] = 2
    with peers.LtappTcpPeer(model.handle) as peer:
        res = run_rapid(tmp_path, program("laser4:", ["LTAPP__Y", "LTAPP__ROT_Y", "LTAPP__GAP"],
                                          ["LTAPP__JOINT_NO=3"]),
                        sio_tcp("laser4:", "LTPROTOBUF", peer.port))
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines() == ["LTAPP__Y 32", "LTAPP__ROT_Y -15", "error SEN_NO_MEAS",
                                       "done"]
    assert model.values["JointNumber"] == 3.0
