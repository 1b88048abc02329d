"""The ABB .cfg reader/writer: the manual's example files, the format's corners, bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

from rapidpy.config import CfgError, format_cfg, load_config_dir, parse_cfg, read_cfg, write_cfg

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "config"


def test_manual_examples_all_load():
    cfg = load_config_dir(EXAMPLES)
    assert cfg.topics == ["MOC", "SIO"]
    assert cfg.warnings == []
    names = [i.name for i in cfg.instances("SIO", "COM_TRP")]
    for expected in ("MetaSensor:", "ScansonicSensor:", "ScoutSensor:", "ServoRobotSensor:",
                     "laser1:", "laser2:", "laser3:", "UCdevice"):
        assert expected in names
    (path_corr,) = cfg.instances("moc", "ext_motion_data")
    assert path_corr["Name"] == "pathCorr" and path_corr["ext_motion_level"] == 2


def test_manual_udpuc_table_values():
    f = read_cfg(EXAMPLES / "sio_9_2_6_udpuc.cfg")
    assert (f.topic, f.header) == ("SIO", "SIO:CFG_1.0:6:1::")
    (uc,) = f.instances("COM_TRP")
    assert uc.as_dict() == {"Name": "UCdevice", "Type": "UDPUC", "PhyChannel": "",
                            "RemoteAdress": "192.168.10.20", "RemotePortNumber": 6510}
    # positions: the instance starts on line 7; RemoteAdress is on the continuation line 8
    assert (uc.pos.line, uc.pos.col) == (7, 7)
    assert (uc.position_of("remoteadress").line, uc.position_of("remoteadress").col) == (8, 7)


FORMAT_CORNERS = """MOC:CFG_1.0:6:0::
# <Info> comment lines start with '#' and some text
#
ARM:

      -name "rob1_1" -upper_joint_bound 2.96713 -lower_joint_bound -2.96713\\
      -use_for_jogging  -offset_x -7.46521E-06 -repos_installed \\
      -mode_id 4

      -name "rob1_2"
#
EIO_CROSS:

      -Res "do1" -Act1 "di1" -Oper1 "AND" -Act2 "di2" -Act2_invert\x20
CAB_TASK_MODULES:
    -File RELEASE:/options/x.sys\\
        -Install -Task "T_ROB1"
"""


def test_format_corners():
    f = parse_cfg(FORMAT_CORNERS, "MOC.cfg")
    a, b = f.instances("ARM")
    assert a.as_dict() == {"name": "rob1_1", "upper_joint_bound": 2.96713,
                           "lower_joint_bound": -2.96713, "use_for_jogging": True,
                           "offset_x": -7.46521e-06, "repos_installed": True, "mode_id": 4}
    assert a["NAME"] == "rob1_1" and "Use_For_Jogging" in a  # case-insensitive
    assert b.name == "rob1_2"
    (cross,) = f.instances("EIO_CROSS")  # an instance without -Name
    assert cross.name is None and cross["act2_invert"] is True
    (mod,) = f.instances("CAB_TASK_MODULES")  # type line without '#', unquoted path value
    assert mod.as_dict() == {"File": "RELEASE:/options/x.sys", "Install": True, "Task": "T_ROB1"}


def test_quoted_value_keeps_spaces_and_dashes():
    f = parse_cfg('EIO:CFG_1.0:6:1::\n#\nEIO_SIGNAL:\n  -Name "a -b" -Label "x  y"\n', "EIO.cfg")
    assert f.instances("EIO_SIGNAL")[0].as_dict() == {"Name": "a -b", "Label": "x  y"}


def test_round_trip_through_the_writer(tmp_path):
    f = parse_cfg(FORMAT_CORNERS, "MOC.cfg")
    out = tmp_path / "MOC.cfg"
    write_cfg(out, f)
    g = read_cfg(out)
    assert {t: [i.as_dict() for i in v] for t, v in g.types.items()} == \
        {t: [i.as_dict() for i in v] for t, v in f.types.items()}
    text = out.read_text()
    assert text.startswith("MOC:CFG_1.0:6:0::\n#\nARM:\n\n      -name \"rob1_1\"")
    assert all(len(line) <= 81 for line in text.splitlines())  # wrapped with '\'


def test_writer_quotes_what_was_quoted():
    f = parse_cfg('SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name "7" -RemotePortNumber 6510\n', "s")
    assert '-Name "7" -RemotePortNumber 6510' in format_cfg(f)


@pytest.mark.parametrize(
    ("text", "line", "col", "message"),
    [
        ("COM_TRP:\n  -Name \"x\"\n", 1, 1, "expected a header like 'SIO:CFG_1.0:6:1::'"),
        ("", 1, 1, "empty file"),
        ("\nMODULE Main\nENDMODULE\n", 2, 1, "a RAPID module, not a configuration file"),
        ("%%%\n  VERSION:1\n%%%\nMODULE Main\n", 1, 1, "a RAPID module, not a configuration file"),
        ("SIO:CFG_1.0:6:1::\n  -Name \"x\"\n", 2, 3, "attribute line before any type line"),
        ("SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name \"x\" Type \"y\"\n", 4, 13,
         "expected an attribute like '-Name \"value\"'"),
        ("SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name \"x\n", 4, 9,
         "unterminated quoted value of -Name"),
        ("SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name \"x\" -\"y\"\n", 4, 13,
         "'-' must be followed by an attribute name"),
        ("SIO:CFG_1.0:6:1::\n#\nCOM_TRP\n  -Name \"x\"\n", 3, 1, "a type line needs a trailing ':'"),
        ("SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name \"x\"\\\n", 4, 12,
         "line continued with '\\' but the file ends"),
    ],
)
def test_malformed_input_is_reported_at_file_line_col(text, line, col, message):
    with pytest.raises(CfgError) as info:
        parse_cfg(text, "bad/SIO.cfg")
    d = info.value.diagnostics[0]
    assert (d.pos.file, d.pos.line, d.pos.col) == ("bad/SIO.cfg", line, col)
    assert message in d.message
    assert str(d).startswith(f"bad/SIO.cfg:{line}:{col}: error: ")


def test_all_errors_are_collected_and_good_lines_kept():
    text = ("SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  Name \"a\"\n  -Name \"b\"\n"
            "  -Name \"c\" oops\n  -Name \"d\"\n")
    f = parse_cfg(text, "SIO.cfg", strict=False)
    assert [d.pos.line for d in f.errors] == [4, 6]
    assert [i.name for i in f.instances("COM_TRP")] == ["b", "d"]


def test_unknown_attributes_are_kept_and_warned_about():
    f = parse_cfg('SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name "u" -Type "UDPUC" -Colour "red"\n',
                  "SIO.cfg")
    (w,) = f.warnings
    assert (w.pos.line, w.pos.col) == (4, 27)
    assert "unknown attribute -Colour of COM_TRP" in w.message
    assert f.instances("COM_TRP")[0]["colour"] == "red"


def test_attribute_given_twice_warns_and_last_wins():
    f = parse_cfg('SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name "u" -Type "A" -Type "UDPUC"\n', "S")
    assert f.instances("COM_TRP")[0]["Type"] == "UDPUC"
    (w,) = f.warnings
    assert "given twice" in w.message and w.notes[0][0].col == 13


def test_unknown_topic_is_a_warning():
    f = parse_cfg("XYZ:CFG_1.0:6:1::\n", "x.cfg")
    assert f.topic == "XYZ" and "unknown topic" in f.warnings[0].message


def test_load_config_dir_reports_errors_of_every_file(tmp_path):
    (tmp_path / "a.cfg").write_text("SIO:CFG_1.0:6:1::\n  -Name \"x\"\n")
    (tmp_path / "b.CFG").write_text("nonsense\n")
    (tmp_path / "notes.txt").write_text("ignored\n")
    with pytest.raises(CfgError) as info:
        load_config_dir(tmp_path)
    assert sorted((Path(d.pos.file).name, d.pos.line) for d in info.value.diagnostics) == \
        [("a.cfg", 2), ("b.CFG", 1)]


def test_files_of_one_topic_are_merged_in_name_order(tmp_path):
    (tmp_path / "1.cfg").write_text('SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name "a"\n')
    (tmp_path / "2.cfg").write_text('SIO:CFG_1.0:6:1::\n#\nCOM_TRP:\n  -Name "b"\n')
    cfg = load_config_dir(tmp_path)
    assert [i.name for i in cfg["SIO"]["COM_TRP"]] == ["a", "b"]


def test_latin1_file(tmp_path):
    p = tmp_path / "EIO.cfg"
    p.write_bytes('EIO:CFG_1.0:6:1::\n#\nEIO_SIGNAL:\n  -Name "d1" -Label "Schwei\xdfen"\n'
                  .encode("latin-1"))
    assert read_cfg(p).instances("EIO_SIGNAL")[0]["Label"] == "Schweißen"
