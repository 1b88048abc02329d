"""Aggregates of numbers on one line (robtargets...) are checked from the shape of their text
and build their nodes only when read (rapidpy.syntax.ast.Aggregate): the same diagnostics,
types and nodes as the general check over built nodes."""

from __future__ import annotations

import pytest

from rapidpy.check import check_program
from rapidpy.loader import load_system
from rapidpy.syntax import ast
from rapidpy.syntax.parser import parse_module

DECLS = [
    # fine
    "CONST robtarget p := [[500.5,-200.25,300],[0.707107,0,0.707107,0],[0,0,-1,0],"
    "[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];",
    "VAR jointtarget j := [[0, -10.5, 20, 0, 90, +0], [9E9, 9E9, 9E9, 9E9, 9E9, 9E9]];",
    "VAR num a{3} := [1, 2, -3];",
    "VAR num m{2, 2} := [[1, 2], [3, 4]];",
    "VAR pos ps{2} := [[1, 2, 3], [4, 5, 6]];",
    "PERS dnum d{2} := [1, 2];",
    "VAR tooldata t := [TRUE, [[0, 0, 100], [1, 0, 0, 0]], [1, [0, 0, 1], [1, 0, 0, 0], 0, 0, 0]];",
    # mistakes: each is reported at the same place with the same words
    "CONST robtarget q := [[1, 2, 3], [1, 0, 0, 0], [0, 0, 0, 0]];",
    "VAR robtarget r := [[1, 2, 3], [1, 0, 0, 0], [0, 0, 0, 0], [1, 2, 3, 4, 5, 6, 7]];",
    "VAR num b{2} := [1, 2, 3];",
    "VAR num c{2, 2} := [[1, 2], [3]];",
    "VAR num e{2, 2} := [1, 2];",
    "VAR pos p2 := [1, 2];",
    "VAR num n := [1];",
    "VAR tooldata t2 := [1, [[0, 0, 100], [1, 0, 0, 0]], [1, [0, 0, 1], [1, 0, 0, 0], 0, 0, 0]];",
    "VAR orient o := [[1, 0, 0, 0]];",
    "VAR string s{2} := [1, 2];",
]


def _module(decl: str) -> str:
    return (f"MODULE M\n  {decl}\n  PROC main()\n    VAR pos x;\n    x := [1, 2, -3];\n"
            f"    x := [1, 2];\n  ENDPROC\nENDMODULE\n")


def _checked(decl: str, expand_first: bool):
    system, sigs = load_system()
    module = parse_module(_module(decl), "m.mod")
    if expand_first:  # every aggregate built before the check: the general path throughout
        built = [n.items for n in ast.iter_nodes(module) if isinstance(n, ast.Aggregate)]
        assert built
    program = check_program([module], system=system, signatures=sigs)
    diags = sorted((str(d.pos), d.severity, d.message) for d in program.diagnostics)
    return module, diags


def _typed_nodes(module: ast.Module) -> list[tuple]:
    return [(type(n).__name__, str(n.pos), getattr(getattr(n, "type", None), "name", None))
            for n in ast.iter_nodes(module) if isinstance(n, ast.Expr)]


@pytest.mark.parametrize("decl", DECLS)
def test_shape_check_agrees_with_the_general_check(decl: str) -> None:
    lazy, lazy_diags = _checked(decl, expand_first=False)
    eager, eager_diags = _checked(decl, expand_first=True)
    assert lazy_diags == eager_diags
    assert _typed_nodes(lazy) == _typed_nodes(eager)


def _line2(diags: list[tuple]) -> list[tuple]:
    return [d for d in diags if d[0].startswith("m.mod:2:")]


def test_statement_aggregates_are_checked_too() -> None:
    _, diags = _checked(DECLS[0], expand_first=False)
    assert diags == [("m.mod:6:10", "error", "aggregate has 2 item(s), record pos has 3 components")]


def test_the_shape_check_is_what_checked_a_robtarget() -> None:
    module, diags = _checked(DECLS[0], expand_first=False)
    assert _line2(diags) == []
    init = module.decls[0].init
    assert not init.expanded and init.typed is not None  # no node was built to check it
    assert init.type.name == "robtarget"
    trans = init.items[0]  # built now, with the types the check found
    assert [type(i).__name__ for i in trans.items] == ["NumLit", "Unary", "NumLit"]
    assert trans.type.name == "pos" and trans.items[1].type.name == "num"
    assert trans.items[1].operand.type.name == "num"


def test_mistakes_are_located_at_the_item() -> None:
    decl = DECLS[14]  # tooldata with robhold 1
    _, diags = _checked(decl, expand_first=False)
    col = 2 + decl.index("[1,") + 2  # the 1 (the module indents declarations by 2)
    assert _line2(diags) == [
        (f"m.mod:2:{col}", "error", "component 'robhold' of tooldata: expected bool, got num")]
    decl = DECLS[9]
    _, diags = _checked(decl, expand_first=False)
    col = 2 + decl.index("[") + 1
    assert _line2(diags) == [(f"m.mod:2:{col}", "error", "array aggregate has 3 item(s), 2 expected")]


def test_built_items_match_the_general_form() -> None:
    """A line break inside the brackets makes the parser take the general `[expr, ...]` form:
    the nodes (kinds, positions, values, texts) are the ones the one-line form builds."""
    one_line = "MODULE M\n  VAR num a{2,3} := [[1, -2.5, +31], [.5, 9E+09, 3]];\nENDMODULE\n"
    general = "MODULE M\n  VAR num a{2,3} := [[1, -2.5, +31], [.5, 9E+09, 3]\n];\nENDMODULE\n"

    def nodes(text: str) -> list[tuple]:
        module = parse_module(text, "m.mod")
        return [(type(n).__name__, str(n.pos), getattr(n, "value", None), getattr(n, "text", None),
                 getattr(n, "op", None)) for n in ast.iter_nodes(module.decls[0].init)]

    assert not parse_module(one_line, "m.mod").decls[0].init.expanded
    assert parse_module(general, "m.mod").decls[0].init.expanded
    assert nodes(one_line) == nodes(general)
    assert ("Unary", "m.mod:2:26", None, None, "-") in nodes(one_line)
    assert ("NumLit", "m.mod:2:33", 31.0, "31", None) in nodes(one_line)
