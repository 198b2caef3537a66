"""The interpreter kernel: runs any model's tape (engines.sim.tape) with one compiled loop.

It offers what a generated kernel module offers (`outputs`, `rates`, `derivatives`, `update`,
`run_fixed_1` .. `run_fixed_4`, same arguments, same results), so runs, solvers and hardware
loops cannot tell the two apart. Its fixed-step loops are the numba kernel's own loop
(engines.sim.fixed_step) with hooks that run the tape where the kernel pastes the model's code.
The interpreter's source is loaded like a generated kernel (engines.sim.kernel_cache.load_kernel),
so its on-disk cache is named by the hash of its source and of the helpers it calls: a changed
helper can never keep running as stale machine code.
"""
from __future__ import annotations

from types import ModuleType

import numpy as np

from labpanel.engines.sim.fixed_step import LoopHooks, Returning, fixed_step_source
from labpanel.engines.sim.kernel_cache import CODEGEN_VERSION, helper_imports, load_kernel
from labpanel.engines.sim.tape import OP, OPCODES, Tape

HELPERS = ("interp1", "pulse_value", "round_half_away", "labpanel.engines.fuzzy.compiled:evaluate_packed")

_OPCODE_CONSTANTS = "\n".join(f"{name} = {code}" for name, code in OP.items())

# One instruction per pass of the loop; the most frequent opcodes are tested first.
_INTERPRETER = '''
@njit(cache=True, error_model="numpy")
def execute(code, reg):
    n = code.shape[0]
    i = 0
    while i < n:
        op = code[i, 0]
        d = code[i, 1]
        a = code[i, 2]
        if op == MOV:
            reg[d] = reg[a]
        elif op == ADD:
            reg[d] = reg[a] + reg[code[i, 3]]
        elif op == SUB:
            reg[d] = reg[a] - reg[code[i, 3]]
        elif op == MUL:
            reg[d] = reg[a] * reg[code[i, 3]]
        elif op == DIV:
            reg[d] = reg[a] / reg[code[i, 3]]
        elif op == SELECT:
            reg[d] = reg[code[i, 3]] if reg[a] != 0.0 else reg[code[i, 4]]
        elif op == NEG:
            reg[d] = -reg[a]
        elif op <= NE:
            b = reg[code[i, 3]]
            if op == LT:
                flag = reg[a] < b
            elif op == LE:
                flag = reg[a] <= b
            elif op == GT:
                flag = reg[a] > b
            elif op == GE:
                flag = reg[a] >= b
            elif op == EQ:
                flag = reg[a] == b
            else:
                flag = reg[a] != b
            reg[d] = 1.0 if flag else 0.0
        elif op == MIN:
            b = reg[code[i, 3]]
            reg[d] = b if b < reg[a] else reg[a]
        elif op == MAX:
            b = reg[code[i, 3]]
            reg[d] = b if b > reg[a] else reg[a]
        elif op == AND:
            reg[d] = 1.0 if (reg[a] != 0.0 and reg[code[i, 3]] != 0.0) else 0.0
        elif op == OR:
            reg[d] = 1.0 if (reg[a] != 0.0 or reg[code[i, 3]] != 0.0) else 0.0
        elif op == NOT:
            reg[d] = 1.0 if reg[a] == 0.0 else 0.0
        elif op == JZ:
            if reg[a] == 0.0:
                i = d
                continue
        elif op == JMP:
            i = d
            continue
        elif op == FIS:
            zy = code[i, 4]
            zw = code[i, 5]
            evaluate_packed(reg[d:a], reg[code[i, 3]:zy], reg[zy:zw], reg[zw:code[i, 6]])
        else:
            reg[d] = _rare(op, reg, code, i)
        i += 1


@njit(cache=True, error_model="numpy")
def _rare(op, reg, code, i):
    """Math functions and helper calls: one call each, so the common loop above stays small."""
    u = reg[code[i, 2]]
    if op == SIN:
        return math.sin(u)
    if op == COS:
        return math.cos(u)
    if op == TAN:
        return math.tan(u)
    if op == EXP:
        return math.exp(u)
    if op == LOG:
        return math.log(u)
    if op == SQRT:
        return math.sqrt(u)
    if op == ABS:
        return abs(u)
    if op == FLOOR:
        return np.floor(u)  # math.floor would give an int64 in numba, which overflows
    if op == CEIL:
        return np.ceil(u)
    if op == ATAN:
        return math.atan(u)
    if op == TANH:
        return math.tanh(u)
    if op == ASIN:
        return math.asin(u)
    if op == ACOS:
        return math.acos(u)
    if op == SINH:
        return math.sinh(u)
    if op == COSH:
        return math.cosh(u)
    if op == LOG10:
        return math.log10(u)
    if op == ROUND:
        return round_half_away(u)
    v = reg[code[i, 3]]
    if op == ATAN2:
        return math.atan2(u, v)
    if op == COPYSIGN:
        return math.copysign(u, v)
    if op == HYPOT:
        return math.hypot(u, v)
    if op == POW:
        return u ** v
    if op == MOD:
        return u % v
    if op == PULSE:
        return pulse_value(u, v, reg[code[i, 4]], reg[code[i, 5]], reg[code[i, 6]])
    if op == INTERP1:
        return interp1(u, reg, code[i, 3], code[i, 4], reg[code[i, 5]])
    return math.nan


@njit(cache=True, error_model="numpy")
def _stage(out_code, der_code, reg, xs, k, t, compute_outputs, x0, dx0):
    """One Runge-Kutta stage: the rates at (t, xs) into k."""
    nx = xs.shape[0]
    reg[0] = t
    for i in range(nx):
        reg[x0 + i] = xs[i]
    if compute_outputs:
        execute(out_code, reg)
    execute(der_code, reg)
    for i in range(nx):
        k[i] = reg[dx0 + i]


@njit(cache=True, error_model="numpy")
def _enter(reg, x, z, p, s0, n_signals, p0, x0, z0):
    for i in range(p.shape[0]):
        reg[p0 + i] = p[i]
    for i in range(x.shape[0]):
        reg[x0 + i] = x[i]
    for i in range(z.shape[0]):
        reg[z0 + i] = z[i]
    for i in range(n_signals):
        reg[s0 + i] = 0.0


@njit(cache=True, error_model="numpy")
def _leave(reg, z, z0):
    for i in range(z.shape[0]):
        z[i] = reg[z0 + i]


@njit(cache=True, error_model="numpy")
def evaluate(codes, t, tm, h, x, z, p, s, dx, reg, regions):
    """Run the programs in `codes` in turn at (t, x): the signals start from s and end in s; dx
    receives the rates and x any state an update sets (a held integrator)."""
    s0, n_signals, p0, x0, dx0, z0 = regions[0], regions[1], regions[2], regions[3], regions[4], regions[5]
    _enter(reg, x, z, p, s0, 0, p0, x0, z0)
    for i in range(n_signals):
        reg[s0 + i] = s[i]
    reg[0] = t
    reg[1] = tm
    reg[2] = h
    for code in codes:
        execute(code, reg)
    for i in range(n_signals):
        s[i] = reg[s0 + i]
    for i in range(dx.shape[0]):
        dx[i] = reg[dx0 + i]
    for i in range(x.shape[0]):
        x[i] = reg[x0 + i]
    _leave(reg, z, z0)
'''


def _record(returning: Returning) -> list[str]:
    return ["out_t[n_rec] = tk", "finite = True", "for j in range(n_out):", "    v = reg[rec[j]]",
            "    out_y[n_rec, j] = v", "    if not math.isfinite(v):", "        finite = False",
            "if check and not finite:", *("    " + line for line in returning("k, n_rec + 1, 1"))]


def _stage_call(t: str, x: str, k: str, with_outputs: bool) -> list[str]:
    return [f"_stage(out_code, der_code, reg, {x}, {k}, {t}, {with_outputs}, x0, dx0)"]


TAPE_HOOKS = LoopHooks(
    prologue=["s0, n_signals, p0, x0, dx0, z0 = regions[0], regions[1], regions[2], regions[3], regions[4], regions[5]",
              "n_out = rec.shape[0]", "has_update = upd_code.shape[0] > 0",
              "_enter(reg, x, z, p, s0, n_signals, p0, x0, z0)", "reg[2] = h"],
    step_outputs=["reg[0] = tk", "reg[1] = tm", "for i in range(nx):", "    reg[x0 + i] = x[i]",
                  "execute(out_code, reg)"],
    record=_record,
    update=["if has_update:", "    reg[0] = tk", "    execute(upd_code, reg)", "    for i in range(nx):",
            "        x[i] = reg[x0 + i]"],
    fresh="not has_update", stage=_stage_call, at_split=["reg[1] = tb"], leave=["_leave(reg, z, z0)"],
    extra_arguments="out_code, der_code, upd_code, reg, regions, rec",
    # nogil: a model's own kernel compiling beside a run (engines.sim.compiler.KernelUpgrade) gets the GIL
    decorator='@njit(cache=True, error_model="numpy", nogil=True)')


def interpreter_source() -> str:
    """The interpreter module's source, with the helpers' hashes in its import lines."""
    loops = "\n\n".join(fixed_step_source(order, TAPE_HOOKS) for order in (1, 2, 3, 4))
    return (f"# LabPanel tape interpreter (codegen {CODEGEN_VERSION}, opcodes {len(OPCODES)}); do not edit.\n"
            "import math\n\nimport numpy as np\nfrom numba import njit\n\n"
            + helper_imports(set(HELPERS)) + "\n" + _OPCODE_CONSTANTS + "\n\n" + _INTERPRETER + "\n\n" + loops)


def load_interpreter() -> ModuleType:
    return load_kernel(interpreter_source())[1]


class TapeKernel:
    """A model's tape bound to the interpreter, with a generated kernel module's functions."""

    def __init__(self, tape: Tape, record_slots: list[int]):
        self.tape = tape
        self.vm = load_interpreter()
        regs = tape.registers
        self.regions = np.array([regs.s0, regs.n_signals, regs.p0, regs.x0, regs.dx0, regs.z0], dtype=np.int64)
        self.record_registers = np.array([regs.s0 + slot for slot in record_slots], dtype=np.int64)
        self._reg = regs.initial()
        self._no_dx = np.zeros(regs.n_states)
        for order in (1, 2, 3, 4):
            setattr(self, f"run_fixed_{order}", self._fixed(order))

    def copy(self) -> "TapeKernel":
        """The same tape and interpreter with registers of its own (for another run beside this one)."""
        twin = object.__new__(TapeKernel)
        twin.__dict__.update(self.__dict__)
        twin._reg = self.tape.registers.initial()
        twin._no_dx = np.zeros(self.tape.registers.n_states)
        for order in (1, 2, 3, 4):
            setattr(twin, f"run_fixed_{order}", twin._fixed(order))
        return twin

    def _fixed(self, order: int):
        loop = getattr(self.vm, f"run_fixed_{order}")

        def run_fixed(t0, h, k0, k1_end, n_total, x, z, p, bps, every, out_t, out_y, check):
            t = self.tape
            return loop(t0, h, k0, k1_end, n_total, x, z, p, bps, every, out_t, out_y, check,
                        t.outputs, t.derivatives, t.update, self._reg, self.regions, self.record_registers)
        run_fixed.__name__ = f"run_fixed_{order}"
        return run_fixed

    def _evaluate(self, codes, t, tm, h, x, z, p, s, dx) -> None:
        self.vm.evaluate(codes, t, tm, h, x, z, p, s, dx, self._reg, self.regions)

    def outputs(self, t, tm, x, z, p, s) -> None:
        self._evaluate((self.tape.outputs,), t, tm, 0.0, x.copy(), z, p, s, self._no_dx)

    def rates(self, t, tm, x, z, p, s, dx) -> None:
        self._evaluate((self.tape.derivatives,), t, tm, 0.0, x.copy(), z, p, s, dx)

    def derivatives(self, t, tm, x, z, p, s, dx) -> None:
        self._evaluate((self.tape.outputs, self.tape.derivatives), t, tm, 0.0, x.copy(), z, p, s, dx)

    def update(self, t, h, x, z, p, s) -> None:
        self._evaluate((self.tape.update,), t, 0.0, h, x, z, p, s, self._no_dx.copy())
