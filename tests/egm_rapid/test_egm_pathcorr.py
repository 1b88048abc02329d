"""EGM path correction from RAPID (EGMActMove + EGMMoveL/C) over real UDP.

The sensor side is ABBRobotEGM (PyPI). Expected offsets are computed by hand from the path
frame of manual §9.1 / facts: travel along world +y with the tool's z pointing down (world -z)
gives path y = z_tool x x = (0,0,-1) x (0,1,0) = (1,0,0), so a correction y = +3 mm moves the
TCP to world x + 3 mm; path z = x x y = (0,0,-1): a correction z = +2 mm moves it down by 2 mm.
A sensor frame whose z is opposite to the tool's (as the manual's tLaser) turns the same
message the other way.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest
from egm_rapid_helpers import EgmPeer, free_udp_port, make_cell, run_module

from rapidpy.motion.rapid_bridge import MotionBridge

pytest.importorskip("ABBRobotEGM")

PROGRAM = """MODULE E
  VAR egmident egmId;
  ! the weld gun of the manual's EGM example, z pointing away from the flange
  PERS tooldata tGun := [TRUE,[[0,0,200],[1,0,0,0]],[1,[0,0,100],[1,0,0,0],0,0,0]];
  CONST robtarget pStart := [[900,-100,500],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  CONST robtarget pMid := [[900,0,500],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  CONST robtarget pEnd := [[900,100,500],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  PROC main()
    MoveJ pStart, v1000, fine, tGun;
    EGMGetId egmId;
    EGMSetupUC ROB_1, egmId, "pathCorr", "UCdevice" \\PathCorr \\APTR \\CommTimeout:=2;
    EGMActMove egmId, {frame} \\SampleRate:=8;
    EGMMoveL egmId, pMid, v100, z5, tGun;
    TPWrite "running " \\Num:=EGMGetState(egmId);
    EGMMoveL egmId, pEnd, v100, fine, tGun;
    TPWrite "after " \\Num:=EGMGetState(egmId);
    EGMReset egmId;
  ENDPROC
ENDMODULE
"""


def _trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _run(tmp_path, reply, frame="tGun.tframe"):
    trace = tmp_path / "trace.csv"
    with EgmPeer(reply) as peer:
        folder = make_cell(tmp_path, peer.port)
        bridge = MotionBridge(trace=trace)
        run = run_module(PROGRAM.format(frame=frame), folder, services_extra={"motion": bridge})
    return run, _trace(trace), peer


def _moving_along_y(tr):
    """Samples of the corrected move (travel along world +y from y = -100 to 100)."""
    return (tr["line"] >= 14) & (tr["y"] > -40) & (tr["y"] < 60)


def test_a_constant_correction_shows_as_a_constant_offset_of_the_tcp(tmp_path):
    run, tr, peer = _run(tmp_path, lambda egm, st: egm.send_to_robot_path_corr([0, 3.0, 2.0],
                                                                                age=1))
    assert run.error is None, run.error
    assert run.value("running") == 2 and run.value("after") == 1
    m = _moving_along_y(tr)
    assert m.sum() > 100
    # travel +y (world), tool z down: path y = z_tool x x = (0,0,-1) x (0,1,0) = (1,0,0),
    # path z = x x y = (0,1,0) x (1,0,0) = (0,0,-1)
    assert np.abs(tr["x"][m] - (900 + 3.0)).max() < 0.1
    assert np.abs(tr["z"][m] - (500 - 2.0)).max() < 0.1
    assert np.abs(tr["corr_y"][m] - 3.0).max() < 1e-6
    assert np.abs(tr["corr_z"][m] - 2.0).max() < 1e-6
    seq = [s.header.seqno for s in peer.states]
    assert seq == list(range(len(seq)))


def test_the_sensor_frame_z_against_the_tool_z_turns_the_correction_over(tmp_path):
    # the manual's tLaser-like frame: z opposite to the tool's (rotated 180 degrees about x)
    run, tr, _ = _run(tmp_path, lambda egm, st: egm.send_to_robot_path_corr([0, 3.0, 2.0],
                                                                             age=1),
                      frame="[[0,50,200],[0,1,0,0]]")
    assert run.error is None, run.error
    m = _moving_along_y(tr)
    assert np.abs(tr["x"][m] - (900 - 3.0)).max() < 0.1
    assert np.abs(tr["z"][m] - (500 + 2.0)).max() < 0.1


def test_ten_percent_packet_loss_keeps_the_path_smooth(tmp_path):
    count = {"n": 0}

    def reply(egm, st):  # a correction growing along the path; every 10th answer is lost
        count["n"] += 1
        if count["n"] % 10 == 0:
            return
        y = st.cartesian_planned.pos.y if st.cartesian_planned else 0.0
        egm.send_to_robot_path_corr([0, 0.02 * (y + 100), 0], age=1)

    run, tr, _ = _run(tmp_path, reply)
    assert run.error is None, run.error
    m = _moving_along_y(tr)
    dx = np.abs(np.diff(tr["x"][m]))
    # 0.02 mm per mm at 100 mm/s and 4 ms samples is 0.008 mm per sample; a lost message
    # holds the value one period (8 ms) and ramps on. The peer is a thread of this process:
    # on a loaded machine an answer can also come a few periods late (one step of 0.056 mm,
    # 7 samples' worth, was seen under load), but the path never falls back by the whole
    # correction (2 to 10 mm here): no step beyond 12 samples' worth
    assert dx.max() < 0.1
    expected = 900 + 0.02 * (tr["y"][m] + 100)
    assert np.abs(tr["x"][m] - expected).max() < 0.5


def test_silence_during_a_corrected_move_is_err_udpuc_comm(tmp_path):
    source = PROGRAM.format(frame="tGun.tframe").replace(
        "    EGMReset egmId;\n  ENDPROC",
        "    EGMReset egmId;\n  ERROR\n    IF ERRNO = ERR_UDPUC_COMM THEN\n"
        "      TPWrite \"comm timeout\";\n      EGMReset egmId;\n      RETURN;\n"
        "    ENDIF\n  ENDPROC")
    folder = make_cell(tmp_path, free_udp_port())
    run = run_module(source, folder)
    assert run.error is None, run.error
    # the first move (with a zone) is queued and the program goes on; the timeout comes
    # while the robot runs it and reaches the program at the next corrected move
    assert run.lines == ["running 2", "comm timeout"]


SIGNAL_PROGRAM = """MODULE S
  VAR egmident egmId;
  PERS tooldata tGun := [TRUE,[[0,0,200],[1,0,0,0]],[1,[0,0,100],[1,0,0,0],0,0,0]];
  CONST robtarget pStart := [[900,-100,500],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  CONST robtarget pEnd := [[900,100,500],[0,0,1,0],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];
  PROC main()
    MoveJ pStart, v1000, fine, tGun;
    SetAO aoCorrY, 1.5;
    SetAO aoCorrZ, -1;
    EGMGetId egmId;
    EGMSetupAO ROB_1, egmId, "pathCorr", aoCorrY, aoCorrZ, aoCorrY, aoCorrZ, aoCorrY, aoCorrZ
      \\PathCorr \\APTR;
    EGMActMove egmId, tGun.tframe \\SampleRate:=48;
    EGMMoveL egmId, pEnd, v100, fine, tGun;
    EGMReset egmId;
  ENDPROC
ENDMODULE
"""

EIO = """EIO:CFG_1.0:6:1::
#
EIO_SIGNAL:

      -Name "aoCorrY" -SignalType "AO" -MinLog -20 -MaxLog 20

      -Name "aoCorrZ" -SignalType "AO" -MinLog -20 -MaxLog 20
"""


def test_signals_give_the_correction_of_egmsetupao(tmp_path):
    import subprocess
    import sys

    folder = make_cell(tmp_path, free_udp_port())
    (folder / "EIO.cfg").write_text(EIO, encoding="utf-8")
    mod = folder / "s.mod"
    mod.write_text(SIGNAL_PROGRAM, encoding="utf-8")
    trace = tmp_path / "t.csv"
    r = subprocess.run([sys.executable, "-m", "rapidpy", "run", str(mod), "--config",
                        str(folder), "--no-persist", "--trace", str(trace)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    tr = _trace(trace)
    line = 1 + SIGNAL_PROGRAM.splitlines().index("    EGMMoveL egmId, pEnd, v100, fine, tGun;")
    m = (tr["line"] == line) & (tr["y"] > -40) & (tr["y"] < 60)
    assert m.sum() > 100
    # AO 1 is path y = world +x (1.5 mm), AO 2 is path z = world -z (-1 mm: up by 1 mm)
    assert np.abs(tr["x"][m] - 901.5).max() < 0.05
    assert np.abs(tr["z"][m] - 501.0).max() < 0.05


def test_a_correction_measured_before_the_one_in_force_is_stale_and_dropped(tmp_path):
    count = {"n": 0}

    def reply(egm, st):  # every other answer claims a measurement 0.5 s old: stale
        count["n"] += 1
        if count["n"] % 2:
            egm.send_to_robot_path_corr([0, 3.0, 0.0], age=1)
        else:
            egm.send_to_robot_path_corr([0, 9.0, 0.0], age=500)

    run, tr, _ = _run(tmp_path, reply)
    assert run.error is None, run.error
    m = _moving_along_y(tr)
    assert np.abs(tr["x"][m] - 903.0).max() < 0.1
