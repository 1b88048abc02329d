"""Fuzzing: every input gives an AST or a RapidSyntaxError, never another exception."""

import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from syntax_samples import FULL, PLACEHOLDERS, SIGNATURES

from rapidpy.diagnostics import RapidSyntaxError
from rapidpy.syntax import ast, is_complete, parse_interactive, parse_module, parse_signatures

# rough RAPID tokens (strings, numbers, names, operators, other characters) of real programs
_TOKEN = re.compile(r'"(?:[^"\n]|"")*"|\d+(?:\.\d*)?(?:[eE][+-]?\d+)?|\w+|:=|<=|>=|<>|\S')
TOKENS = [_TOKEN.findall(src) for src in (FULL, PLACEHOLDERS)]
SIG_TOKENS = _TOKEN.findall(SIGNATURES)

FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def outcome(fn, text):
    """The parse result, or the RapidSyntaxError (any other exception fails the test)."""
    try:
        return fn(text)
    except RapidSyntaxError as err:
        assert err.pos.line >= 0 and isinstance(err.message, str) and err.message
        assert not err.message.startswith("internal parser error"), err.message
        assert err.format()  # the caret line can always be drawn
        return err


@st.composite
def mutated(draw, sources=TOKENS):
    tokens = list(draw(st.sampled_from(sources)))
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(tokens) - 1))
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "insert"]))
        if op == "delete" and len(tokens) > 1:
            del tokens[i]
        elif op == "duplicate":
            tokens.insert(i, tokens[i])
        elif op == "swap":
            j = draw(st.integers(0, len(tokens) - 1))
            tokens[i], tokens[j] = tokens[j], tokens[i]
        else:
            tokens.insert(i, draw(st.sampled_from(
                [";", ",", "(", ")", "\\", ":=", "IF", "ENDIF", "ENDPROC", "<EXP>", '"', "%", "{", "NOT"]
            )))
    sep = draw(st.sampled_from([" ", "\n", "\r\n", "\t"]))
    return sep.join(tokens)


@FUZZ
@given(st.binary(max_size=300))
def test_random_bytes(data):
    text = data.decode("latin-1")
    result = outcome(parse_module, text)
    assert isinstance(result, (ast.Module, RapidSyntaxError))
    assert isinstance(outcome(parse_interactive, text), (list, RapidSyntaxError))
    assert is_complete(text) in (True, False)


@FUZZ
@given(st.text(max_size=200))
def test_random_text_after_module_start(text):
    result = outcome(parse_module, "MODULE m\nPROC p()\n" + text)
    assert isinstance(result, (ast.Module, RapidSyntaxError))


@FUZZ
@given(mutated())
def test_mutated_programs(text):
    result = outcome(parse_module, text)
    assert isinstance(result, (ast.Module, RapidSyntaxError))
    assert is_complete(text) in (True, False)


@FUZZ
@given(mutated(sources=[SIG_TOKENS]))
def test_mutated_signatures(text):
    result = outcome(parse_signatures, text)
    assert isinstance(result, (ast.SignatureFile, RapidSyntaxError))


def test_pathological_nesting():
    for text in [
        "MODULE m PROC p() x := " + "NOT " * 3000 + "a; ENDPROC ENDMODULE",
        "MODULE m PROC p() x := " + "(" * 3000 + "1" + ")" * 3000 + "; ENDPROC ENDMODULE",
        "MODULE m PROC p() x := " + "- " * 3000 + "1; ENDPROC ENDMODULE",
        "MODULE m PROC p() x := " + "[" * 3000 + "1" + "]" * 3000 + "; ENDPROC ENDMODULE",
        "MODULE m PROC p() " + "IF a THEN " * 1500 + "ENDIF " * 1500 + "ENDPROC ENDMODULE",
        "MODULE m PROC p() x := " + " + ".join(["1"] * 5000) + "; ENDPROC ENDMODULE",
    ]:
        assert isinstance(outcome(parse_module, text), (ast.Module, RapidSyntaxError))


def _both_paths(text: str, start: str) -> tuple[str, str]:
    from rapidpy.syntax import parser as rapid_parser

    results = []
    for fast in (True, False):
        try:
            results.append(repr(rapid_parser._run(text, "<f>", start, fast=fast)))
        except RapidSyntaxError as err:
            results.append(str(err))
    return results[0], results[1]


@FUZZ
@given(mutated())
def test_fast_path_agrees_with_lark_on_mutations(text):
    fast, slow = _both_paths(text, "module")
    assert fast == slow


PIECES = list('abIF <>=%"\\;:,.()[]{}0x1e+-*/!\n\r\t?|') + [
    "<EXP>", "<SMT>", "<ID>", "<VAR>", "%%%", "REF", "NOT", "ENDIF", "IF", " THEN ", "x:=",
    "VAR num ", "PROC p()", "ENDPROC", '"s"', ".5", "1E5",
]


@FUZZ
@given(st.lists(st.sampled_from(PIECES), max_size=25).map("".join))
def test_fast_path_agrees_with_lark_on_token_soup(text):
    # found: a comment `!a` right before the end was once read as the name `a` by the fast path
    for start in ("interactive", "expression"):
        fast, slow = _both_paths(text, start)
        assert fast == slow
    fast, slow = _both_paths(f"MODULE m\nPROC p()\n{text}\nENDPROC ENDMODULE", "module")
    assert fast == slow


def test_comment_at_end_is_not_a_name():
    fast, slow = _both_paths("!a", "expression")
    assert fast == slow and "unexpected end of file" in fast


@pytest.mark.parametrize("agg", [
    "[1,2,3]", "[[1, -2 ,3],[ +4,5]]", "[0x1F,0b101,-0o17]", "[[0x10,2],[3,4]]",
    "[[[1,2],[3]],[4]]", "[[[[1]]]]", "[1,[2,[3,[4]]]]", "[ .5 , 5. , 1E+3 ,-1e-3 ]",
    "[[500.5,-200.25,300],[0.707107,0,0.707107,0],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]]",
])
def test_number_aggregates_agree_with_lark(agg):
    """The fast lexer's NUMAGG is decimal-only and lark's is not: an aggregate of hex numbers
    or one deeper than three levels takes the general form, and both give the same nodes."""
    text = f"MODULE m\nCONST num a{{1}} := {agg};\nPROC p()\n  x := {agg};\nENDPROC\nENDMODULE\n"
    fast, slow = _both_paths(text, "module")
    assert fast == slow
    assert "Aggregate(" in fast
