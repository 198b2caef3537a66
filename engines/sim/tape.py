"""Translate a model's generated block code into a tape: instructions for the interpreter kernel.

numba needs about 35 ms of compile time per block, so a 500-block diagram would wait 25 s before
its first step. A tape needs none: the interpreter (engines.sim.interpreter) is compiled once per
install and runs any model's tape, a few times slower per step than a kernel compiled for the
model. The block code that blocks emit (engines.blocks.base.Emit) stays the one description of
what a block computes; this module reads it with `ast` and never executes it.

Every value lives in one float64 register file:

    [t, tm, h | constants | signals s | block temporaries and expression results | p | x | dx | z]

so `s[k]`, `p[k]`, `x[k]`, `dx[k]`, `z[k]` and a block's named temporaries are all plain register
numbers, and an instruction is a row [opcode, destination, operand, operand, ...] of an int64
array. Both branches of `a if c else b` are evaluated (block code has no side effects in
expressions, and x/0 gives Inf, never an exception), which keeps the tape free of jumps but for
`if` statements.
"""
from __future__ import annotations

import ast
from dataclasses import dataclass, field

import numpy as np

from labpanel.engines.sim.lowering import LoweredModel

WIDTH = 7  # opcode + up to six operands (the FIS call has six)

# Opcodes, numbered by how often models use them (the interpreter tests them in this order).
OPCODES = ("MOV", "ADD", "SUB", "MUL", "DIV", "SELECT", "NEG", "LT", "LE", "GT", "GE", "EQ", "NE",
           "MIN", "MAX", "AND", "OR", "NOT", "JZ", "JMP", "SIN", "COS", "TAN", "EXP", "LOG", "SQRT",
           "ABS", "FLOOR", "CEIL", "ATAN", "TANH", "ASIN", "ACOS", "SINH", "COSH", "LOG10", "ROUND",
           "ATAN2", "COPYSIGN", "HYPOT", "POW", "MOD", "PULSE", "INTERP1", "FIS")
OP = {name: code for code, name in enumerate(OPCODES)}

T, TM, H = 0, 1, 2  # registers of the stage time, the step's start time and the step size

_BINARY = {ast.Add: "ADD", ast.Sub: "SUB", ast.Mult: "MUL", ast.Div: "DIV", ast.Pow: "POW", ast.Mod: "MOD"}
_COMPARE = {ast.Lt: "LT", ast.LtE: "LE", ast.Gt: "GT", ast.GtE: "GE", ast.Eq: "EQ", ast.NotEq: "NE"}
_MATH_1 = {"sin": "SIN", "cos": "COS", "tan": "TAN", "exp": "EXP", "log": "LOG", "sqrt": "SQRT",
           "fabs": "ABS", "floor": "FLOOR", "ceil": "CEIL", "atan": "ATAN", "tanh": "TANH", "asin": "ASIN",
           "acos": "ACOS", "sinh": "SINH", "cosh": "COSH", "log10": "LOG10"}
_MATH_2 = {"atan2": "ATAN2", "copysign": "COPYSIGN", "hypot": "HYPOT", "pow": "POW", "fmod": None}
_ARRAYS = ("s", "p", "x", "dx", "z")


class TapeUnsupported(Exception):
    """Block code the tape cannot express; the model is compiled by numba instead."""


@dataclass
class Registers:
    """Where each region of the register file starts, and its total size."""

    n_signals: int
    n_params: int
    n_states: int
    n_memory: int
    constants: list[float] = field(default_factory=list)
    temporaries: int = 0

    @property
    def c0(self) -> int:
        return 3

    @property
    def s0(self) -> int:
        return self.c0 + len(self.constants)

    @property
    def tmp0(self) -> int:
        return self.s0 + self.n_signals

    @property
    def p0(self) -> int:
        return self.tmp0 + self.temporaries

    @property
    def x0(self) -> int:
        return self.p0 + self.n_params

    @property
    def dx0(self) -> int:
        return self.x0 + self.n_states

    @property
    def z0(self) -> int:
        return self.dx0 + self.n_states

    @property
    def size(self) -> int:
        return self.z0 + self.n_memory

    def initial(self) -> np.ndarray:
        """A register file with the constants in place and everything else zero."""
        reg = np.zeros(self.size)
        reg[self.c0:self.s0] = self.constants
        return reg


@dataclass
class Tape:
    """A model's three programs and the register layout they share."""

    outputs: np.ndarray  # every signal, in feedthrough order
    derivatives: np.ndarray  # every state's rate (reads signals computed by `outputs`)
    update: np.ndarray  # once per step: memories and integrator limits
    registers: Registers


class _Translator:
    """Turns the statements of all three programs into instructions over one register file.

    Registers are first numbered in kinds (constant k, signal k, temporary k, p/x/dx/z k) and
    resolved to absolute numbers once every program is read, when the region sizes are known.
    """

    def __init__(self, n_signals: int, n_params: int, n_states: int, n_memory: int):
        self.sizes = {"s": n_signals, "p": n_params, "x": n_states, "dx": n_states, "z": n_memory}
        self.constants: dict[float, int] = {}
        self.names: dict[str, int] = {}
        self.temporaries = 0

    # -- operands: (kind, index) pairs until `resolve` -------------------------------------------------
    def constant(self, value: float) -> tuple[str, int]:
        value = float(value)
        key = value if value == value else "nan"  # NaN is not equal to itself: key it by name
        if key not in self.constants:
            self.constants[key] = len(self.constants)  # type: ignore[index]
        return ("c", self.constants[key])  # type: ignore[index]

    def temporary(self) -> tuple[str, int]:
        self.temporaries += 1
        return ("tmp", self.temporaries - 1)

    def named(self, name: str) -> tuple[str, int]:
        if name in ("t", "tm", "h"):
            return ("fixed", {"t": T, "tm": TM, "h": H}[name])
        if name in _ARRAYS or name in ("math", "np"):
            raise TapeUnsupported(f"{name!r} used as a value")
        if name not in self.names:
            self.names[name] = self.temporary()[1]
        return ("tmp", self.names[name])

    def element(self, node: ast.Subscript) -> tuple[str, int]:
        array = node.value.id if isinstance(node.value, ast.Name) else None
        index = node.slice
        if array not in _ARRAYS or not (isinstance(index, ast.Constant) and type(index.value) is int):
            raise TapeUnsupported(ast.unparse(node))
        if not 0 <= index.value < self.sizes[array]:
            raise TapeUnsupported(f"{ast.unparse(node)} is outside the model's {array}")
        return (array, index.value)

    def span(self, node: ast.expr, array: str) -> tuple[tuple[str, int], tuple[str, int]]:
        """`p[a:b]` as the registers of its first element and one past its last."""
        if not (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id == array
                and isinstance(node.slice, ast.Slice) and node.slice.step is None):
            raise TapeUnsupported(ast.unparse(node))
        lo, hi = node.slice.lower, node.slice.upper
        if not all(isinstance(b, ast.Constant) and type(b.value) is int for b in (lo, hi)):
            raise TapeUnsupported(ast.unparse(node))
        if not 0 <= lo.value <= hi.value <= self.sizes[array]:  # type: ignore[union-attr]
            raise TapeUnsupported(f"{ast.unparse(node)} is outside the model's {array}")
        return (array, lo.value), (array, hi.value)  # type: ignore[union-attr]

    # -- statements ----------------------------------------------------------------------------------------
    def program(self, statements: list[ast.stmt]) -> list[list]:
        code: list[list] = []
        for statement in statements:
            self.statement(statement, code)
        return code

    def statement(self, node: ast.stmt, code: list[list]) -> None:
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            self.expression(node.value, code, self.target(node.targets[0]))
        elif isinstance(node, ast.AugAssign) and type(node.op) in _BINARY:
            target = self.target(node.target)
            value = self.expression(node.value, code)
            code.append([_BINARY[type(node.op)], target, target, value])
        elif isinstance(node, ast.If):
            test = self.expression(node.test, code, as_test=True)
            jump_to_else = ["JZ", None, test]
            code.append(jump_to_else)
            for inner in node.body:
                self.statement(inner, code)
            if node.orelse:
                jump_to_end = ["JMP", None]
                code.append(jump_to_end)
                jump_to_else[1] = len(code)
                for inner in node.orelse:
                    self.statement(inner, code)
                jump_to_end[1] = len(code)
            else:
                jump_to_else[1] = len(code)
        elif isinstance(node, ast.Expr) and isinstance(node.value, ast.Call) and _callee(node.value) == "evaluate_packed":
            args = node.value.args
            if len(args) != 4 or node.value.keywords:
                raise TapeUnsupported(ast.unparse(node))
            packed = self.span(args[0], "p")
            x, y, work = (self.span(a, "z") for a in args[1:])
            if not (x[1] == y[0] and y[1] == work[0]):
                raise TapeUnsupported("the FIS's input, output and work spans are not adjacent")
            code.append(["FIS", packed[0], packed[1], x[0], y[0], work[0], work[1]])
        elif isinstance(node, ast.Pass):
            pass
        else:
            raise TapeUnsupported(ast.unparse(node))

    def target(self, node: ast.expr) -> tuple[str, int]:
        if isinstance(node, ast.Subscript):
            where = self.element(node)
            if where[0] == "p":
                raise TapeUnsupported("block code writes a parameter")
            return where
        if isinstance(node, ast.Name) and node.id not in ("t", "tm", "h"):
            return self.named(node.id)
        raise TapeUnsupported(ast.unparse(node))

    # -- expressions ---------------------------------------------------------------------------------------
    def expression(self, node: ast.expr, code: list[list], into: tuple[str, int] | None = None,
                   as_test: bool = False) -> tuple[str, int]:
        """Instructions computing the expression; returns the register holding it (`into` if given).
        `as_test`: only its truth counts (an `if` or `x if c else y` test, an operand of and/or/not)."""
        leaf = self.leaf(node)
        if leaf is not None:
            if into is not None:
                code.append(["MOV", into, leaf])
                return into
            return leaf
        dest = into if into is not None else self.temporary()
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            a, b = self.expression(node.left, code), self.expression(node.right, code)
            code.append([_BINARY[type(node.op)], dest, a, b])
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            code.append(["NEG", dest, self.expression(node.operand, code)])
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.UAdd):
            code.append(["MOV", dest, self.expression(node.operand, code)])
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            code.append(["NOT", dest, self.expression(node.operand, code, as_test=True)])
        elif isinstance(node, ast.Compare):
            self.compare(node, code, dest)
        elif isinstance(node, ast.BoolOp):
            # Only as a test: Python's `a or b` is a value (a or b itself), the tape's is 1.0 or 0.0.
            if not as_test:
                raise TapeUnsupported(f"{ast.unparse(node)} used as a value, not as a test")
            op = "AND" if isinstance(node.op, ast.And) else "OR"
            acc = self.truth(node.values[0], code)
            for value in node.values[1:]:
                acc_next = dest if value is node.values[-1] else self.temporary()
                code.append([op, acc_next, acc, self.truth(value, code)])
                acc = acc_next
        elif isinstance(node, ast.IfExp):
            test = self.expression(node.test, code, as_test=True)
            a, b = self.expression(node.body, code), self.expression(node.orelse, code)
            code.append(["SELECT", dest, test, a, b])
        elif isinstance(node, ast.Call):
            self.call(node, code, dest)
        else:
            raise TapeUnsupported(ast.unparse(node))
        return dest

    def leaf(self, node: ast.expr) -> tuple[str, int] | None:
        if isinstance(node, ast.Constant) and type(node.value) in (int, float, bool):
            return self.constant(node.value)
        if isinstance(node, ast.Name):
            return self.named(node.id)
        if isinstance(node, ast.Subscript):
            return self.element(node)
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "math":
            if node.attr in ("pi", "e", "inf", "tau"):
                import math
                return self.constant(getattr(math, node.attr))
        return None

    def truth(self, node: ast.expr, code: list[list]) -> tuple[str, int]:
        """A value as 1.0 or 0.0: comparisons and logic already are; anything else is compared to 0."""
        value = self.expression(node, code, as_test=True)
        if isinstance(node, (ast.Compare, ast.BoolOp)) or (isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not)):
            return value
        flag = self.temporary()
        code.append(["NE", flag, value, self.constant(0.0)])
        return flag

    def compare(self, node: ast.Compare, code: list[list], dest: tuple[str, int]) -> None:
        if not all(type(op) in _COMPARE for op in node.ops):
            raise TapeUnsupported(ast.unparse(node))
        left = self.expression(node.left, code)
        results = []
        for op, right_node in zip(node.ops, node.comparators):  # a < b < c is a < b and b < c
            right = self.expression(right_node, code)
            out = dest if len(node.ops) == 1 else self.temporary()
            code.append([_COMPARE[type(op)], out, left, right])
            results.append(out)
            left = right
        acc = results[0]
        for k, value in enumerate(results[1:], start=1):
            acc_next = dest if k == len(results) - 1 else self.temporary()
            code.append(["AND", acc_next, acc, value])
            acc = acc_next

    def call(self, node: ast.Call, code: list[list], dest: tuple[str, int]) -> None:
        name, args = _callee(node), node.args
        if node.keywords:
            raise TapeUnsupported(ast.unparse(node))
        if name in ("min", "max") and len(args) >= 2:
            acc = self.expression(args[0], code)
            for k, arg in enumerate(args[1:], start=1):
                acc_next = dest if k == len(args) - 1 else self.temporary()
                code.append([name.upper(), acc_next, acc, self.expression(arg, code)])
                acc = acc_next
        elif name == "abs" and len(args) == 1:
            code.append(["ABS", dest, self.expression(args[0], code)])
        elif name == "float" and len(args) == 1:
            code.append(["MOV", dest, self.expression(args[0], code)])
        elif name.startswith("math.") and name[5:] in _MATH_1 and len(args) == 1:
            code.append([_MATH_1[name[5:]], dest, self.expression(args[0], code)])
        elif name.startswith("math.") and _MATH_2.get(name[5:]) and len(args) == 2:
            code.append([_MATH_2[name[5:]], dest, self.expression(args[0], code), self.expression(args[1], code)])
        elif name == "pulse_value" and len(args) == 5:
            code.append(["PULSE", dest] + [self.expression(a, code) for a in args])
        elif name == "round_half_away" and len(args) == 1:
            code.append(["ROUND", dest, self.expression(args[0], code)])
        elif name == "interp1" and len(args) == 5:
            # interp1(u, p, offset, n, extrapolate): the table is p[offset:offset + 2n]
            offset, n = args[2], args[3]
            if not (isinstance(args[1], ast.Name) and args[1].id == "p" and all(
                    isinstance(a, ast.Constant) and type(a.value) is int for a in (offset, n))):
                raise TapeUnsupported(ast.unparse(node))
            if not 0 <= offset.value <= offset.value + 2 * n.value <= self.sizes["p"]:  # type: ignore[union-attr]
                raise TapeUnsupported(f"{ast.unparse(node)} reads outside the model's p")
            code.append(["INTERP1", dest, self.expression(args[0], code), ("p", offset.value),  # type: ignore[union-attr]
                         ("n", n.value), self.expression(args[4], code)])  # type: ignore[union-attr]
        else:
            raise TapeUnsupported(ast.unparse(node))

    # -- final numbering -----------------------------------------------------------------------------------
    def resolve(self, code: list[list], regs: Registers) -> np.ndarray:
        base = {"c": regs.c0, "s": regs.s0, "tmp": regs.tmp0, "p": regs.p0, "x": regs.x0, "dx": regs.dx0,
                "z": regs.z0, "fixed": 0, "n": 0}
        table = np.zeros((len(code), WIDTH), dtype=np.int64)
        for row, instruction in enumerate(code):
            table[row, 0] = OP[instruction[0]]
            for col, operand in enumerate(instruction[1:], start=1):
                table[row, col] = operand if isinstance(operand, int) else base[operand[0]] + operand[1]
        return table


def _callee(node: ast.Call) -> str:
    func = node.func
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name):
        return f"{func.value.id}.{func.attr}"
    return ""


def translate(outputs: list[str], derivatives: list[str], update: list[str], *, n_signals: int,
              n_params: int, n_states: int, n_memory: int) -> Tape:
    """The tape of three programs given as lines of block code (as Emit collects them).

    Raises TapeUnsupported for code outside what blocks emit today (then compile with numba)."""
    programs = []
    for lines in (outputs, derivatives, update):
        try:
            programs.append(ast.parse("\n".join(lines)).body)
        except SyntaxError as exc:
            raise TapeUnsupported(f"block code does not parse: {exc}") from None
    return _translate(programs, n_signals, n_params, n_states, n_memory)


def translate_lowered(lowered: LoweredModel) -> Tape:
    """The tape of a lowered model (engines.sim.lowering): the statements the numba kernel pastes."""
    lay = lowered.layout
    programs = [lowered.statements(parts) for parts in (lowered.outputs, lowered.derivatives, lowered.update)]
    return _translate(programs, lay.n_signals, lay.n_params, lay.n_states, lay.n_memory)


def _translate(programs: list[list[ast.stmt]], n_signals: int, n_params: int, n_states: int, n_memory: int) -> Tape:
    tr = _Translator(n_signals, n_params, n_states, n_memory)
    codes = [tr.program(statements) for statements in programs]
    constants = [0.0] * len(tr.constants)
    for value, k in tr.constants.items():
        constants[k] = float("nan") if value == "nan" else float(value)
    regs = Registers(n_signals, n_params, n_states, n_memory, constants, tr.temporaries)
    out, der, upd = (tr.resolve(code, regs) for code in codes)
    return Tape(out, der, upd, regs)
