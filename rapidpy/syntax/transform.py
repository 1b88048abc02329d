"""Build the RAPID AST (rapidpy.syntax.ast) inside lark's LALR parser.

One method per grammar rule (or alias), named like it, receiving the rule's children; lark calls
them on each reduction, so no parse tree is ever built. Positions come from the first token of
each construct (`Position(path, line, column)`), which is cheaper than propagate_positions.
Binary expressions arrive as a left-recursive chain and each operator is inserted where its
priority puts it (see `binary`); the priority table is documented in grammar/rapid.lark.
"""

from __future__ import annotations

from rapidpy.diagnostics import Position, RapidSyntaxError
from rapidpy.syntax import ast
from rapidpy.syntax.lexer_util import LiteralError, decode_number, decode_string, init_span

# binary operator priorities by token type (higher binds tighter); NOT sits at 3 and unary
# minus/plus above all (they apply to one operand, built at once by prefixed_op)
PREC = {
    "OR": 1, "XOR": 1, "AND": 2,
    "LT": 4, "LE": 4, "EQ": 4, "GE": 4, "GT": 4, "NE": 4,
    "PLUS": 5, "MINUS": 5, "STAR": 6, "SLASH": 6, "DIV": 6, "MOD": 6,
}
OP_PREC = {  # the same by ast.Binary.op
    "OR": 1, "XOR": 1, "AND": 2, "<": 4, "<=": 4, "=": 4, ">=": 4, ">": 4, "<>": 4,
    "+": 5, "-": 5, "*": 6, "/": 6, "DIV": 6, "MOD": 6,
}
NOT_PREC = 3
REL_PREC = 4


_new_tuple = tuple.__new__


def make_position(file: str, line: int, col: int) -> Position:
    """Position(file, line, col) without the named tuple's Python-level __new__."""
    return _new_tuple(Position, (file, line, col))


class RuleTree:
    """The value of a rule the transformer has no method for: only lark's generated
    repetition rules (`__x_star_0`), whose children the parent rule's filter splices in."""

    __slots__ = ("data", "children")

    def __init__(self, data: str, children: list) -> None:
        self.data = data
        self.children = children


class RapidTransformer:
    """Lark callbacks producing ast nodes; `path`/`text` are set per parse by the parser.

    A plain object, not a lark Transformer: lark's LALR parser only looks its callbacks up by
    rule name (and `__default__`), so parsing through the fast path needs no lark import.
    Tokens are read through `.type`, `.value`, `.line`, `.column`, `.start_pos`, `.end_pos`
    only, so lark's Token and the fast path's Tok both work.
    """

    def __init__(self) -> None:
        self.path = "<string>"
        self.text = ""
        self.allow_ref = False
        self.open: set[int] = set()  # ids of expression nodes no parenthesis has closed yet
        #: number spelling -> value, per parse: decoding a float costs several times a dict
        #: lookup, and position data repeats its numbers (0, 1, 9E+09, quaternions)
        self.numbers: dict[str, float] = {}

    def reset(self, path: str, text: str, allow_ref: bool) -> None:
        """Prepare for one parse (also before lark re-parses after a fast-path fallback)."""
        self.path, self.text, self.allow_ref = path, text, allow_ref
        self.open = set()
        self.numbers = {}

    def __default__(self, data: str, children: list, _meta) -> RuleTree:
        return RuleTree(data, children)

    # ------------------------------------------------------------ helpers

    def _pos(self, tok) -> Position:
        return _new_tuple(Position, (self.path, tok.line, tok.column))

    def _error(self, tok, message: str, offset: int = 0) -> RapidSyntaxError:
        return RapidSyntaxError(Position(self.path, tok.line, tok.column + offset), message)

    # ------------------------------------------------------------ files

    def module(self, c):
        header, mod, name, attrs, decls, _end = c
        return ast.Module(
            self._pos(mod), name.value, attrs or [], decls, path=self.path, text=self.text,
            header=header.value if header is not None else None,
        )

    def module_attrs(self, c):
        return [a for a in c if type(a) is str]

    def module_attr(self, c):
        return c[0].value.upper()

    def decl_list(self, c):
        if not c:
            return []
        c[0].append(c[1])
        return c[0]

    signature_list = decl_list
    repl_list = decl_list
    field_list = decl_list
    stmt_list = decl_list
    elseif_list = decl_list
    case_list = decl_list
    body = decl_list

    def signatures(self, c):
        return ast.SignatureFile(Position(self.path, 1, 1), self.path, c[0])

    def signature(self, c):
        kw = c[0]
        if kw.type == "PROC":
            return ast.Signature(self._pos(kw), "PROC", c[1].value, c[2] or [])
        return ast.Signature(self._pos(kw), "FUNC", c[2].value, c[3] or [], rtype=c[1])

    def interactive(self, c):
        return c[0]

    def expression(self, c):
        return c[0]

    # ------------------------------------------------------------ declarations

    def data_decl(self, c):
        scope, storage, typ, name, dims, assign, init, semi = c
        first = scope if scope is not None else storage
        span = init_span(self.text, assign.end_pos, semi.start_pos) if assign is not None else None
        return ast.DataDecl(
            self._pos(first), storage.type, scope.type if scope is not None else None, typ,
            name.value, dims, init, span, semi.start_pos,
        )

    def dims(self, c):
        return c[0]

    def dim_list(self, c):
        if len(c) == 1:
            return [c[0]]
        c[0].append(c[1])
        return c[0]

    expr_list = dim_list
    params = dim_list

    def record_decl(self, c):
        local, kw, name, fields, _end = c
        first = local if local is not None else kw
        return ast.RecordDecl(self._pos(first), name.value, fields, local is not None)

    def record_field(self, c):
        return ast.RecordField(c[0].pos, c[0], c[1].value)

    def alias_decl(self, c):
        local, kw, base, name = c
        first = local if local is not None else kw
        return ast.AliasDecl(self._pos(first), base, name.value, local is not None)

    def _routine(self, kind, local, kw, rtype, name, params, body, backward, error, undo, end):
        data: list[ast.DataDecl] = []
        stmts: list[ast.Stmt] = []
        for item in body:
            if isinstance(item, ast.DataDecl):
                if stmts:
                    raise RapidSyntaxError(
                        item.pos,
                        f"data declaration after the first statement of {kind} {name.value}: "
                        "routine data must be declared before the statements",
                    )
                if item.scope is not None:
                    raise RapidSyntaxError(
                        item.pos, f"routine data cannot be {item.scope} (only module data can)"
                    )
                data.append(item)
            else:
                stmts.append(item)
        first = local if local is not None else kw
        return ast.Routine(
            self._pos(first), kind, name.value, params or [], data, stmts, rtype=rtype,
            local=local is not None, backward=backward, error=error, undo=undo,
            end_pos=self._pos(end),
        )

    def proc_decl(self, c):
        local, kw, name, params, body, backward, error, undo, end = c
        return self._routine("PROC", local, kw, None, name, params, body, backward, error, undo, end)

    def func_decl(self, c):
        local, kw, rtype, name, params, body, backward, error, undo, end = c
        return self._routine("FUNC", local, kw, rtype, name, params, body, backward, error, undo, end)

    def trap_decl(self, c):
        local, kw, name, body, backward, error, undo, end = c
        return self._routine("TRAP", local, kw, None, name, None, body, backward, error, undo, end)

    def backward(self, c):
        return c[1]

    def undo(self, c):
        return c[1]

    def error_handler(self, c):
        return ast.ErrorHandler(self._pos(c[0]), c[1], c[2])

    def param_group(self, c):
        return ast.ParamGroup(c[0].pos, [c[0]])

    def opt_group(self, c):
        bslash, param = c
        param.optional = True
        param.pos = self._pos(bslash)
        return ast.ParamGroup(param.pos, [param])

    def alt_group(self, c):
        group, param = c[0], c[-1]
        param.optional = group.params[0].optional
        group.params.append(param)
        return group

    def param(self, c):
        mode, typ, name, dims = c
        if mode is not None and mode.type == "REF" and not self.allow_ref:
            raise self._error(mode, "REF parameters exist only in signature files")
        pos = self._pos(mode) if mode is not None else typ.pos
        return ast.Param(pos, mode.type if mode is not None else "", typ, name.value, dims=dims or 0)

    def param_dims(self, c):
        return len(c)

    def type_ref(self, c):
        tok = c[0]
        return ast.TypeRef(_new_tuple(Position, (self.path, tok.line, tok.column)), tok.value)

    # ------------------------------------------------------------ statements

    def assign(self, c):
        return ast.Assign(c[0].pos, c[0], c[2])

    def proc_call(self, c):
        tok = c[0]
        return ast.ProcCall(_new_tuple(Position, (self.path, tok.line, tok.column)), tok.value,
                            c[1] or [])

    def late_call(self, c):
        return ast.ProcCall(self._pos(c[0]), None, c[2] or [], late=c[1])

    def ph_stmt(self, c):
        return ast.PlaceholderStmt(self._pos(c[0]), "SMT")

    def if_stmt(self, c):
        kw, cond, body, elseifs, _else, orelse, _end = c
        branches = [(cond, body)]
        branches.extend(elseifs)
        return ast.If(self._pos(kw), branches, orelse)

    def compact_if(self, c):
        return ast.If(self._pos(c[0]), [(c[1], [c[2]])], None, compact=True)

    def elseif(self, c):
        if len(c) == 1:  # <EIT>
            return (ast.Placeholder(self._pos(c[0]), "EIT"), [])
        return (c[1], c[2])

    def for_stmt(self, c):
        kw, var, start, stop, step, body = c
        return ast.For(self._pos(kw), var.value, start, stop, step, body)

    def while_stmt(self, c):
        return ast.While(self._pos(c[0]), c[1], c[2])

    def test_stmt(self, c):
        kw, subject, cases, _default, default = c
        return ast.Test(self._pos(kw), subject, cases, default)

    def case_clause(self, c):
        if len(c) == 1:  # <CSE>
            pos = self._pos(c[0])
            return ast.Case(pos, [ast.Placeholder(pos, "CSE")], [])
        return ast.Case(self._pos(c[0]), c[1], c[2])

    def label_stmt(self, c):
        return ast.Label(self._pos(c[0]), c[0].value)

    def goto_stmt(self, c):
        return ast.Goto(self._pos(c[0]), c[1].value)

    def return_stmt(self, c):
        return ast.Return(self._pos(c[0]), c[1])

    def raise_stmt(self, c):
        return ast.Raise(self._pos(c[0]), c[1])

    def retry_stmt(self, c):
        return ast.Retry(self._pos(c[0]))

    def trynext_stmt(self, c):
        return ast.TryNext(self._pos(c[0]))

    def exit_stmt(self, c):
        return ast.Exit(self._pos(c[0]))

    def connect_stmt(self, c):
        return ast.Connect(self._pos(c[0]), c[1], c[2].value, self._pos(c[2]))

    # ------------------------------------------------------------ arguments

    def args(self, c):
        if len(c) == 1:
            return [c[0]]
        c[0].append(c[1])
        return c[0]

    def pos_arg(self, c):
        return ast.Arg(c[0].pos, None, c[0])

    def named_arg(self, c):
        return ast.Arg(self._pos(c[0]), c[0].value, c[2])

    def opt_arg(self, c):
        return ast.Arg(self._pos(c[0]), c[1].value, c[3], True)

    def cond_arg(self, c):
        return ast.Arg(
            self._pos(c[0]), c[1].value, None, True, ast.Name(self._pos(c[2]), c[2].value)
        )

    def ph_arg(self, c):
        pos = self._pos(c[0])
        return ast.Arg(pos, None, ast.Placeholder(pos, "ARG"))

    # ------------------------------------------------------------ expressions
    #
    # `a op b op c ...` arrives left to right (expr_chain is left-recursive). Each new operator
    # is inserted where precedence puts it: walk down the right spine of the tree built so far
    # while the nodes there bind looser than the new operator, and make the first node that
    # does not the new operator's left operand. Nodes built here are "open" (their id is in
    # self.open) until a parenthesis closes them; a NOT built by prefixed_op is open too and
    # binds looser than comparisons, so `NOT a = b` becomes NOT (a = b).

    def binary(self, c):
        left, op, right = c
        prec = PREC[op.type]
        open_ = self.open
        if prec > NOT_PREC and type(right) is ast.Unary and id(right) in open_:
            raise RapidSyntaxError(right.pos, "NOT needs parentheses here, e.g. a = (NOT b)")
        parent = None
        node = left
        while id(node) in open_:
            t = type(node)
            if t is ast.Binary:
                if OP_PREC[node.op] >= prec:
                    break
                parent = node
                node = node.right
            elif t is ast.Unary:  # an open NOT
                if NOT_PREC >= prec:
                    break
                parent = node
                node = node.operand
            else:
                break
        if prec == REL_PREC and type(node) is ast.Binary and id(node) in open_ and OP_PREC[node.op] == REL_PREC:
            raise self._error(
                op, f"comparisons cannot be chained: put parentheses around one comparison "
                f"before '{op.value}'"
            )
        new = ast.Binary(node.pos, op.value.upper(), node, right)
        open_.add(id(new))
        if parent is None:
            return new
        if type(parent) is ast.Binary:
            parent.right = new
        else:
            parent.operand = new
        return left

    def prefixed_op(self, c):
        op, rest = c
        if op.type != "NOT" and type(rest) is ast.Unary and id(rest) in self.open:  # -NOT a
            raise RapidSyntaxError(rest.pos, "NOT needs parentheses here, e.g. a = (NOT b)")
        if op.type == "NOT":  # NOT NOT a is fine
            node = ast.Unary(self._pos(op), "NOT", rest)
            self.open.add(id(node))
            return node
        return ast.Unary(self._pos(op), op.value, rest)  # unary minus/plus binds tightest

    def paren(self, c):
        self.open.discard(id(c[0]))
        return c[0]

    def number(self, c):
        tok = c[0]
        return self.number_node(tok.value, tok.line, tok.column)

    def number_node(self, text: str, line: int, col: int) -> ast.NumLit:
        """NumLit of a NUMBER token (also called by the fast path's tokenizer)."""
        value = self.numbers.get(text)
        if value is None:
            value = self.numbers[text] = decode_number(text)
        return ast.NumLit(make_position(self.path, line, col), value, text)

    def number_aggregate(self, c):
        """A NUMAGG token (`[[1,2,3],[1,0,0,0]]` on one line): an Aggregate that builds its
        NumLit / Unary / Aggregate items from the text when they are first read (ast)."""
        tok = c[0]
        return ast.Aggregate(_new_tuple(Position, (self.path, tok.line, tok.column)), None,
                             numbers=tok.value)

    def string(self, c):
        tok = c[0]
        try:
            value = decode_string(tok.value)
        except LiteralError as exc:
            raise self._error(tok, exc.message, exc.offset) from None
        return ast.StrLit(self._pos(tok), value)

    def true(self, c):
        return ast.BoolLit(self._pos(c[0]), True)

    def false(self, c):
        return ast.BoolLit(self._pos(c[0]), False)

    def aggregate(self, c):
        return ast.Aggregate(self._pos(c[0]), c[1])

    def placeholder(self, c):
        return ast.Placeholder(self._pos(c[0]), c[0].type[3:])

    def name_ref(self, c):  # the most frequent node: its position is built inline
        tok = c[0]
        return ast.Name(_new_tuple(Position, (self.path, tok.line, tok.column)), tok.value)

    def call(self, c):
        return ast.Call(self._pos(c[0]), c[0].value, c[1] or [])

    def component(self, c):
        return ast.Component(c[0].pos, c[0], c[1].value)

    def index(self, c):
        return ast.Index(c[0].pos, c[0], c[1])
