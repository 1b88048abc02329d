"""Runs that do not end: `rapidpy run --max-time SECONDS` stops a program that would wait for
ever (as a controller does) at that much simulated time, with its PERS written back; a program
stuck where nothing left can make it go on is stopped there. Both exit with status 4."""

from __future__ import annotations

from pathlib import Path

from task_helpers import make_backup, rapidpy

WAITS = """MODULE W
PERS num ticks := 0;
PROC main()
    VAR num never := 0;
    TPWrite "before";
    ticks := 7;
    WaitUntil never = 1;
    TPWrite "after";
ENDPROC
ENDMODULE
"""


def _run_file(tmp_path: Path, text: str, *options: str):
    """`rapidpy run` of `text` written as m.mod; (the completed process, the module path)."""
    mod = tmp_path / "m.mod"
    mod.write_text(text, encoding="utf-8")
    return rapidpy("run", str(mod), *options), mod


def test_a_single_file_run_stops_at_the_limit(tmp_path: Path) -> None:
    r, mod = _run_file(tmp_path, WAITS, "--max-time", "3")
    assert r.returncode == 4, r.stderr
    assert r.stdout == "before\n"
    assert "the simulated time limit of 3 s was reached before the program ended" in r.stderr
    assert "PERS num ticks := 7;" in mod.read_text(encoding="utf-8")  # written back


def test_a_program_that_ends_in_time_is_not_affected(tmp_path: Path) -> None:
    r, _ = _run_file(tmp_path, 'MODULE O\nPROC main()\n  WaitTime 2;\n  TPWrite "done";\n'
                               'ENDPROC\nENDMODULE\n', "--no-persist", "--max-time", "2.5")
    assert r.returncode == 0, r.stderr
    assert r.stdout == "done\n"


def test_a_backup_stops_every_task_at_the_limit(tmp_path: Path) -> None:
    clock = """MODULE C
PROC main()
    WHILE TRUE DO
        WaitTime 1;
        TPWrite "tick";
    ENDWHILE
ENDPROC
ENDMODULE
"""
    backup = make_backup(tmp_path / "bk", [
        ("T_ROB1", '-Type "NORMAL" -MotionTask', {"W.mod": WAITS}),
        ("T_CLOCK", '-Type "NORMAL"', {"C.mod": clock}),
    ])
    r = rapidpy("run", str(backup), "--max-time", "3.5")
    assert r.returncode == 4, r.stderr
    assert r.stdout.splitlines() == ["before", "tick", "tick", "tick"]  # at 1, 2 and 3 s
    assert "the simulated time limit of 3.5 s was reached" in r.stderr
    w = backup / "RAPID" / "TASK1" / "PROGMOD" / "W.mod"
    assert "PERS num ticks := 7;" in w.read_text(encoding="utf-8")


def test_the_limit_must_be_a_positive_number(tmp_path: Path) -> None:
    for bad in ("0", "-1", "soon", "inf"):
        r, _ = _run_file(tmp_path, WAITS, "--max-time", bad)
        assert r.returncode == 2
        assert "--max-time" in r.stderr and "Traceback" not in r.stderr


STUCK = """MODULE S
PERS num seen := 0;
PROC main()
    seen := 1;
    StopMove;
    MoveL Offs(CRobT(), 10, 0, 0), v100, fine, tool0;
    TPWrite "never";
ENDPROC
ENDMODULE
"""


def test_a_robot_nobody_can_restart_ends_the_run_with_status_4(tmp_path: Path) -> None:
    r, mod = _run_file(tmp_path, STUCK)
    assert r.returncode == 4, r.stderr
    assert r.stdout == ""
    assert "the robot is stopped (StopMove) and nothing is left that could start it" in r.stderr
    assert "PERS num seen := 1;" in mod.read_text(encoding="utf-8")


def test_a_stuck_motion_task_of_a_backup_ends_the_run_with_status_4(tmp_path: Path) -> None:
    backup = make_backup(tmp_path / "bk", [
        ("T_ROB1", '-Type "NORMAL" -MotionTask', {"S.mod": STUCK}),
        ("T_OTHER", '-Type "NORMAL"', {"O.mod": 'MODULE O\nPROC main()\n  TPWrite "other";\n'
                                                'ENDPROC\nENDMODULE\n'}),
    ])
    r = rapidpy("run", str(backup), "--no-persist")
    assert r.returncode == 4, r.stderr
    assert r.stdout == "other\n"
    assert "task T_ROB1: in-position wait: the robot is stopped (StopMove)" in r.stderr
