"""Friendly RAPID syntax errors from lark's UnexpectedInput.

Three sources, tried in order:
1. lexer errors, explained by looking at the offending text (unterminated string, identifier
   longer than 32 characters, stray character);
2. a table of known-bad snippets matched with lark's `match_examples` (same parser state as
   the error means the same mistake);
3. the parser's own state: the expected terminals and the value stack, which still holds the
   keyword tokens of every open block, so a missing ENDIF can name the IF it should close.
The message says what was found and what was expected in RAPID terms; the position is the
offending token, or just after the previous token when a `;` is missing at the end of a line.
"""

from __future__ import annotations

import re

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from rapidpy.diagnostics import Position, RapidSyntaxError
from rapidpy.syntax import ast
from rapidpy.syntax.lexer_util import MAX_NAME, RESERVED, code_end_before, line_col

# block closer -> (opener terminal, what it closes)
CLOSERS = {
    "ENDIF": "IF", "ENDFOR": "FOR", "ENDWHILE": "WHILE", "ENDTEST": "TEST",
    "ENDPROC": "PROC", "ENDFUNC": "FUNC", "ENDTRAP": "TRAP", "ENDRECORD": "RECORD",
    "ENDMODULE": "MODULE",
}

_PUNCT = {
    "SEMI": "';'", "COMMA": "','", "COLON": "':'", "ASSIGN": "':='", "LPAR": "'('",
    "RPAR": "')'", "LBRACE": "'{'", "RBRACE": "'}'", "LSQB": "'['", "RSQB": "']'",
    "BSLASH": "'\\'", "VBAR": "'|'", "QMARK": "'?'", "DOT": "'.'", "PERCENT": "'%'",
    "LT": "'<'", "LE": "'<='", "EQ": "'='", "GE": "'>='", "GT": "'>'", "NE": "'<>'",
    "PLUS": "'+'", "MINUS": "'-'", "STAR": "'*'", "SLASH": "'/'",
}
_EXPR_START = {"NUMBER", "NUMAGG", "STRING", "TRUE", "FALSE", "LSQB", "LPAR", "PH_EXP", "NOT",
               "MINUS"}
_OPERATORS = {
    "OR", "XOR", "AND", "LT", "LE", "EQ", "GE", "GT", "NE", "PLUS", "MINUS", "STAR", "SLASH",
    "DIV", "MOD",
}
_STMT_START = {
    "NAME", "PERCENT", "IF", "FOR", "WHILE", "TEST", "GOTO", "RETURN", "RAISE", "RETRY",
    "TRYNEXT", "EXIT", "CONNECT", "PH_SMT", "PH_VAR", "PH_ID",
}
# keywords that structure code (never mistaken for a name)
_STRUCTURAL = {
    "ELSE", "ELSEIF", "THEN", "DO", "CASE", "DEFAULT", "BACKWARD", "ERROR", "UNDO", "FROM",
    "TO", "STEP", "WITH", *CLOSERS,
}
_OPENERS = {"IF", "FOR", "WHILE", "TEST", "PROC", "FUNC", "TRAP", "RECORD", "MODULE"}

# known mistakes: message -> snippets that end in that mistake (module start rule)
EXAMPLES: dict[str, list[str]] = {
    "missing THEN after the IF condition (or a single statement for the one-line IF)": [
        "MODULE m PROC p() IF a ENDIF ENDPROC ENDMODULE",
    ],
    "missing DO after the WHILE condition": [
        "MODULE m PROC p() WHILE a x := 1; ENDWHILE ENDPROC ENDMODULE",
    ],
    "the parameter list needs parentheses: PROC name() or PROC name(num x)": [
        "MODULE m PROC p ENDPROC ENDMODULE",
    ],
    "':=' expected: RAPID assigns with ':=', '=' is a comparison": [
        "MODULE m PROC p() x = 1; ENDPROC ENDMODULE",
    ],
    "a FUNC needs a return type: FUNC num name(...)": [
        "MODULE m FUNC f() ENDFUNC ENDMODULE",
    ],
    "a TRAP has no parameter list: TRAP name ... ENDTRAP": [
        "MODULE m TRAP t() ENDTRAP ENDMODULE",
    ],
    "FOR needs FROM: FOR i FROM 1 TO 10 DO": [
        "MODULE m PROC p() FOR i := 1 TO 2 DO ENDFOR ENDPROC ENDMODULE",
    ],
    "a data declaration needs a type and a name, e.g. VAR num count;": [
        "MODULE m VAR a; ENDMODULE",
    ],
}


def _display(tok: Token) -> str:
    t = tok.type
    if t == "$END":
        return "end of file"
    if t == "NAME":
        return f"name '{tok.value}'"
    if t == "NUMBER":
        return f"number {tok.value}"
    if t == "NUMAGG":
        return "aggregate " + (tok.value if len(tok.value) <= 30 else tok.value[:27] + "...")
    if t == "STRING":
        return "string " + (tok.value if len(tok.value) <= 30 else tok.value[:27] + '..."')
    if t in RESERVED:
        return f"'{tok.value}'"
    if t.startswith("PH_"):
        return f"placeholder {tok.value}"
    if t == "HEADER":
        return "%%% header"
    return f"'{tok.value}'"


def _expected_text(expected: set[str]) -> str:
    items: list[str] = []
    rest = set(expected)
    if "$END" in rest:
        items.append("end of file")
        rest.discard("$END")
    if rest & {"ENDPROC", "ENDFUNC", "ENDTRAP"}:
        rest -= {"LOCAL", "TASK"}  # the grammar takes them to explain them (not routine data)
    if len(rest & _STMT_START) >= 5:
        items.append("a statement")
        rest -= _STMT_START
    if rest & _EXPR_START and "NUMBER" in rest:
        items.append("an expression")
        rest -= _EXPR_START | {"NAME", "PLUS", "PH_VAR", "PH_ID"}
    if "NAME" in rest:
        items.append("a name")
        rest.discard("NAME")
    ops = rest & _OPERATORS
    if ops:
        rest -= _OPERATORS
    words = sorted(f"'{t}'" for t in rest if t in RESERVED or t == "REF")
    puncts = sorted(_PUNCT[t] for t in rest if t in _PUNCT)
    items += puncts + words
    if ops:
        items.append("an operator")
    if not items:
        return "something else"
    if len(items) > 7:
        items = items[:7] + ["..."]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " or " + items[-1]


def _open_block(value_stack: list, opener: str) -> Token | None:
    for item in reversed(value_stack):
        if isinstance(item, Token) and item.type == opener:
            return item
    return None


def _innermost_block(value_stack: list) -> Token | None:
    for item in reversed(value_stack):
        if isinstance(item, Token) and item.type in _OPENERS:
            return item
    return None


def _error(path: str, line: int, col: int, message: str, at_eof: bool = False) -> RapidSyntaxError:
    err = RapidSyntaxError(Position(path, line, col), message)
    err.at_eof = at_eof  # type: ignore[attr-defined]  # read by is_complete()
    return err


_LONG_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def _lex_error(exc: UnexpectedCharacters, text: str, path: str) -> RapidSyntaxError:
    pos = exc.pos_in_stream
    line, col = exc.line, exc.column
    ch = text[pos] if pos < len(text) else ""
    if ch == '"':
        return _error(path, line, col, "unterminated string: a string must end with '\"' on the same line")
    if ch.isascii() and ch.isalpha():
        m = _LONG_NAME.match(text, pos)
        if m and len(m.group()) > MAX_NAME:
            return _error(
                path, line, col,
                f"identifier longer than {MAX_NAME} characters: '{m.group()[:40]}...' "
                f"({len(m.group())} characters)",
            )
    if text.startswith("%%%", pos):
        return _error(path, line, col, "unterminated %%% header: it must end with a line '%%%'", True)
    if ch == "<" and text[pos : pos + 5].upper() in ("<SMT>", "<EXP>", "<ARG>", "<VAR>", "<DIM>"):
        return _error(path, line, col, f"placeholder {text[pos:pos + 5]} cannot stand here")
    shown = repr(ch) if ch.isprintable() and ch != " " else f"U+{ord(ch):04X}" if ch else "end of file"
    return _error(path, line, col, f"unexpected character {shown}")


def describe_error(exc: UnexpectedInput, text: str, path: str, start: str) -> RapidSyntaxError:
    """Turn a lark error into a RapidSyntaxError with a RAPID-level message."""
    if isinstance(exc, UnexpectedCharacters):
        return _lex_error(exc, text, path)
    if not isinstance(exc, UnexpectedToken):
        return _error(path, getattr(exc, "line", 1) or 1, getattr(exc, "column", 1) or 1, str(exc))
    tok = exc.token
    try:  # what the parser would really accept here (LALR merges states; `expected` may lie)
        expected = set(exc.accepts or exc.expected or ())
    except Exception:
        expected = set(exc.expected or ())
    at_eof = tok.type == "$END"
    if at_eof:
        line, col = line_col(text, len(text))
    else:
        line, col = tok.line, tok.column
    found = _display(tok)
    if tok.type == "PERCENT" and text.startswith("%%%", tok.start_pos):
        return _error(path, line, col, "unterminated %%% header: it must end with a line '%%%'", True)
    stack = exc.state.value_stack if exc.state is not None else []

    # a block closer is expected: name the block that is still open
    closers = [c for c in CLOSERS if c in expected]
    if closers and (at_eof or tok.type in CLOSERS or tok.type in ("ENDMODULE",)):
        closer = closers[0]
        opener = _open_block(stack, CLOSERS[closer])
        where = f" at {opener.line}:{opener.column}" if opener is not None else ""
        return _error(
            path, line, col, f"{closer} expected to close {CLOSERS[closer]}{where}, found {found}",
            at_eof,
        )

    # a missing ';' (at the end of a line: point just after the previous token)
    if "SEMI" in expected and not at_eof and tok.type not in _OPERATORS:
        end = code_end_before(text, tok.start_pos)
        pline, pcol = line_col(text, end)
        if pline < tok.line:
            what = _ending(stack, start)
            return _error(path, pline, pcol, f"expected ';' after {what}, found {found}")
        if "COMMA" not in expected:
            what = _ending(stack, start)
            return _error(path, line, col, f"expected ';' after {what}, found {found}")

    if start == "module" and not at_eof:
        label = _match_table(exc)
        if label is not None:
            return _error(path, line, col, f"{label} (found {found})")

    if tok.type in _STRUCTURAL:
        block = _innermost_block(stack)
        inside = f" inside {block.value.upper()} at {block.line}:{block.column}" if block else ""
        return _error(
            path, line, col, f"unexpected {found}{inside}; expected {_expected_text(expected)}"
        )
    if tok.type in RESERVED and "NAME" in expected:
        return _error(
            path, line, col,
            f"'{tok.value}' is a reserved word and cannot be used as a name here; "
            f"expected {_expected_text(expected)}",
        )
    if at_eof:
        return _error(
            path, line, col, f"unexpected end of file; expected {_expected_text(expected)}", True
        )
    return _error(path, line, col, f"unexpected {found}; expected {_expected_text(expected)}")


def _ending(stack: list, start: str) -> str:
    """'declaration' or 'statement': what the missing ';' would end."""
    for item in reversed(stack):
        if isinstance(item, Token):
            if item.type in ("VAR", "PERS", "CONST", "ALIAS", "RECORD"):
                return "declaration"
            if item.type in ("NAME", "ASSIGN", "LSQB", "BSLASH") or item.type in _OPERATORS:
                continue
            return "statement"
        if isinstance(item, ast.TypeRef):
            return "declaration"
        if isinstance(item, (ast.Expr, ast.Arg)):
            continue
        return "statement"
    return "statement"


def _match_table(exc: UnexpectedToken) -> str | None:
    """The message of the known-bad snippet that fails in the same parser state, if any."""
    from rapidpy.syntax.parser import _get_parser  # the parser imports this module

    parser, _tr = _get_parser()

    def parse(snippet: str):
        try:
            return parser.parse(snippet, start="module")
        except RapidSyntaxError:
            return None

    try:
        return exc.match_examples(parse, EXAMPLES, use_accepts=True)
    except Exception:  # a table problem must never hide the real error
        return None
