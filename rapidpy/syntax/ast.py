"""The RAPID abstract syntax tree.

Every node carries `pos` (file:line:col of its first token). Names keep the spelling of the
source; RAPID is case-insensitive, so every lookup uses `name.lower()` (helper `key()`).

Fields after the `# --- filled by the checker ---` marker of a class are not set by the
parser: the checker (rapidpy.check) writes them, the compiler (rapidpy.interp) reads them, in
the style of starlark-go's resolver bindings. They are documented in rapidpy/check/binding.py.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from rapidpy.diagnostics import Position

Storage = Literal["VAR", "PERS", "CONST"]
ParamMode = Literal["", "VAR", "PERS", "INOUT", "REF"]


def key(name: str) -> str:
    """The case-insensitive lookup key of a RAPID identifier."""
    return name.lower()


@dataclass(slots=True, eq=False)
class Node:
    pos: Position


# ---------------------------------------------------------------- expressions


@dataclass(slots=True, eq=False)
class Expr(Node):
    # --- filled by the checker ---
    type: Any = field(default=None, kw_only=True)  # rapidpy.types.RapidType of the value


@dataclass(slots=True, eq=False)
class NumLit(Expr):
    value: float
    text: str


@dataclass(slots=True, eq=False)
class StrLit(Expr):
    value: str  # escapes ("" and \hh) already decoded


@dataclass(slots=True, eq=False)
class BoolLit(Expr):
    value: bool


@dataclass(slots=True, eq=False)
class Name(Expr):
    """A reference to data (variable, persistent, constant, parameter) by name."""

    name: str
    # --- filled by the checker ---
    binding: Any = field(default=None, kw_only=True)  # rapidpy.check.binding.Binding


@dataclass(slots=True, eq=False)
class Component(Expr):
    """`base.field` of a record."""

    base: Expr
    field: str
    # --- filled by the checker ---
    index: int = field(default=-1, kw_only=True)  # position of the field in the record


@dataclass(slots=True, eq=False)
class Index(Expr):
    """`base{i}`, `base{i, j}`, `base{i, j, k}` (1-based)."""

    base: Expr
    indices: list[Expr]


@dataclass(slots=True, eq=False)
class Call(Expr):
    """A function call `Name(args)`."""

    name: str
    args: list[Arg]
    # --- filled by the checker ---
    target: Any = field(default=None, kw_only=True)  # rapidpy.check.binding.RoutineSymbol
    bound: Any = field(default=None, kw_only=True)  # list[BoundArg | None], one per param


@dataclass(slots=True, eq=False)
class Unary(Expr):
    op: str  # "NOT", "-", "+"
    operand: Expr


@dataclass(slots=True, eq=False)
class Binary(Expr):
    op: str  # upper case: "+", "-", "*", "/", "DIV", "MOD", "<", "<=", "=", ">=", ">", "<>", "AND", "OR", "XOR"
    left: Expr
    right: Expr


@dataclass(slots=True, eq=False)
class Aggregate(Expr):
    """`[e1, e2, ...]`: a record or array value. `numbers_only` (a hint for the checker, not
    part of the value): True when the parser knows every leaf is a number literal (its NUMAGG
    form, e.g. a robtarget), so no name, call or operator is inside."""

    items: list[Expr]
    numbers_only: bool = field(default=False, kw_only=True, repr=False)


@dataclass(slots=True, eq=False)
class Placeholder(Expr):
    """An editor placeholder such as `<EXP>`, `<VAR>`, `<ID>`: legal text, never runnable."""

    kind: str  # "EXP", "VAR", "ARG", "SMT", "DIM", "TDN", "DDN", "RDN", "CSE", "EIT", "ID"


@dataclass(slots=True, eq=False)
class Arg(Node):
    """One argument of a call.

    - positional `expr`:            name=None, value=expr
    - named required `P := expr`:   name="P", value=expr, optional=False
    - optional `\\P := expr`:       name="P", value=expr, optional=True
    - switch / optional w/o value `\\P`: name="P", value=None, optional=True
    - conditional `\\P ? Q`:        name="P", optional=True, conditional=Name("Q")
    """

    name: str | None
    value: Expr | None
    optional: bool = False
    conditional: Expr | None = None


# ---------------------------------------------------------------- statements


@dataclass(slots=True, eq=False)
class Stmt(Node):
    pass


@dataclass(slots=True, eq=False)
class Assign(Stmt):
    target: Expr  # Name, Component or Index
    value: Expr


@dataclass(slots=True, eq=False)
class ProcCall(Stmt):
    """`Name args;` or late binding `%expr% args;` (then name is None)."""

    name: str | None
    args: list[Arg]
    late: Expr | None = None
    # --- filled by the checker ---
    target: Any = field(default=None, kw_only=True)  # RoutineSymbol (None for late binding)
    bound: Any = field(default=None, kw_only=True)  # list[BoundArg | None], one per param


@dataclass(slots=True, eq=False)
class If(Stmt):
    """IF/ELSEIF/ELSE; `compact` marks the one-line form `IF cond stmt;`."""

    branches: list[tuple[Expr, list[Stmt]]]
    orelse: list[Stmt] | None = None
    compact: bool = False


@dataclass(slots=True, eq=False)
class For(Stmt):
    var: str
    start: Expr
    stop: Expr
    step: Expr | None
    body: list[Stmt]
    # --- filled by the checker ---
    binding: Any = field(default=None, kw_only=True)  # Binding of the loop variable


@dataclass(slots=True, eq=False)
class While(Stmt):
    cond: Expr
    body: list[Stmt]


@dataclass(slots=True, eq=False)
class Case(Node):
    values: list[Expr]
    body: list[Stmt]


@dataclass(slots=True, eq=False)
class Test(Stmt):
    subject: Expr
    cases: list[Case]
    default: list[Stmt] | None = None


@dataclass(slots=True, eq=False)
class Goto(Stmt):
    label: str


@dataclass(slots=True, eq=False)
class Label(Stmt):
    name: str


@dataclass(slots=True, eq=False)
class Return(Stmt):
    value: Expr | None = None


@dataclass(slots=True, eq=False)
class Raise(Stmt):
    value: Expr | None = None


@dataclass(slots=True, eq=False)
class Retry(Stmt):
    pass


@dataclass(slots=True, eq=False)
class TryNext(Stmt):
    pass


@dataclass(slots=True, eq=False)
class Exit(Stmt):
    pass


@dataclass(slots=True, eq=False)
class Connect(Stmt):
    """`CONNECT intno WITH trap;`"""

    target: Expr
    trap: str
    trap_pos: Position | None = None  # where the TRAP name is written
    # --- filled by the checker ---
    trap_target: Any = field(default=None, kw_only=True)  # RoutineSymbol of the TRAP


@dataclass(slots=True, eq=False)
class PlaceholderStmt(Stmt):
    """`<SMT>` standing for a statement."""

    kind: str


# ---------------------------------------------------------------- declarations


@dataclass(slots=True, eq=False)
class TypeRef(Node):
    name: str  # may also be a placeholder like "<TDN>"


@dataclass(slots=True, eq=False)
class DataDecl(Node):
    """`[LOCAL|TASK] VAR|PERS|CONST type name [{dims}] [:= init];`

    `init_span` is the (start, end) character offset of the initializer text in the file and
    `end_offset` the offset of the terminating `;`; PERS write-back replaces exactly that text.
    """

    storage: Storage
    scope: str | None  # None, "LOCAL" or "TASK"
    type: TypeRef
    name: str
    dims: list[Expr] | None = None
    init: Expr | None = None
    init_span: tuple[int, int] | None = None
    end_offset: int | None = None
    # --- filled by the checker ---
    symbol: Any = field(default=None, kw_only=True)  # rapidpy.check.binding.DataSymbol


@dataclass(slots=True, eq=False)
class RecordField(Node):
    type: TypeRef
    name: str


@dataclass(slots=True, eq=False)
class RecordDecl(Node):
    name: str
    fields: list[RecordField]
    local: bool = False


@dataclass(slots=True, eq=False)
class AliasDecl(Node):
    base: TypeRef
    name: str
    local: bool = False


@dataclass(slots=True, eq=False)
class Param(Node):
    """One parameter: `[VAR|PERS|INOUT] type name [{*[,*[,*]]}]`; `optional` for `\\`."""

    mode: ParamMode
    type: TypeRef
    name: str
    optional: bool = False
    dims: int = 0  # number of `*` in `{*,*}`


@dataclass(slots=True, eq=False)
class ParamGroup(Node):
    """A required parameter (one member) or an optional group of alternatives `\\a | b`."""

    params: list[Param]

    @property
    def optional(self) -> bool:
        return self.params[0].optional


@dataclass(slots=True, eq=False)
class ErrorHandler(Node):
    """`ERROR [(e1, e2, ...)]` and its statements; errnos None means "all errors"."""

    errnos: list[Expr] | None
    body: list[Stmt]


@dataclass(slots=True, eq=False)
class Routine(Node):
    """PROC, FUNC or TRAP with its local data, body and handlers."""

    kind: Literal["PROC", "FUNC", "TRAP"]
    name: str
    params: list[ParamGroup]
    data: list[DataDecl]
    body: list[Stmt]
    rtype: TypeRef | None = None  # FUNC only
    local: bool = False
    backward: list[Stmt] | None = None
    error: ErrorHandler | None = None
    undo: list[Stmt] | None = None
    end_pos: Position | None = None  # position of ENDPROC/ENDFUNC/ENDTRAP
    # --- filled by the checker ---
    symbol: Any = field(default=None, kw_only=True)  # rapidpy.check.binding.RoutineSymbol


Decl = DataDecl | RecordDecl | AliasDecl | Routine


@dataclass(slots=True, eq=False)
class Module(Node):
    """One module file; `text` is the exact source (for PERS write-back)."""

    name: str
    attrs: list[str]  # upper case: SYSMODULE, NOSTEPIN, VIEWONLY, READONLY, NOVIEW
    decls: list[Decl]
    path: str = ""
    text: str = ""
    header: str | None = None  # the `%%% ... %%%` header, if any


@dataclass(slots=True, eq=False)
class Signature(Node):
    """A built-in routine declared in stdlib/signatures/*.sig: `PROC name(params);` or
    `FUNC type name(params);` (no body; executed natively)."""

    kind: Literal["PROC", "FUNC"]
    name: str
    params: list[ParamGroup]
    rtype: TypeRef | None = None


@dataclass(slots=True, eq=False)
class SignatureFile(Node):
    path: str
    signatures: list[Signature]


# convenient tuple for isinstance checks in later passes
STATEMENTS = (
    Assign, ProcCall, If, For, While, Test, Goto, Label, Return, Raise, Retry, TryNext, Exit,
    Connect, PlaceholderStmt,
)


#: fields that hold checker annotations or positions, not sub-nodes
_NOT_CHILDREN = frozenset(("pos", "type", "binding", "target", "bound", "trap_target", "symbol",
                           "trap_pos", "end_pos"))


def iter_nodes(node: Any):
    """Every AST node below (and including) `node`, parents before children."""
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, Node):
            yield n
            for name in n.__dataclass_fields__:
                if name in _NOT_CHILDREN:
                    continue
                stack.append(getattr(n, name))
        elif isinstance(n, (list, tuple)):
            stack.extend(reversed(n))
