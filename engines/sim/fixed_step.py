"""The fixed-step Runge-Kutta loop, written once for both back ends.

`fixed_step_source(order, hooks)` is the source of `run_fixed_<order>`: steps k0 .. k1_end-1 from
t0 + k*h, recording every `every`-th step. It returns (next k, samples recorded, status): status
1 NaN/Inf, 2 a state beyond 1e12. A step that a breakpoint (a Step's edge) falls inside is split
there; `tm`, the time the (sub)step started, is what jumping signals read, so they are constant
inside every (sub)step. `fresh` says the signals were just computed at the step's start, so the
first stage need not compute them again.

The back ends differ only in how the model's code is run, which they give as `LoopHooks`: the
numba kernel (engines.sim.compiler) pastes the model's statements in, the tape interpreter
(engines.sim.interpreter) calls its `execute` on the model's programs.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

# numba's "numpy" error model: x/0 gives Inf or NaN, as LabVIEW does, and the NaN/Inf check
# reports it, instead of an exception from inside the kernel.
DECORATOR = '@njit(cache=True, error_model="numpy")'
ARGUMENTS = "t0, h, k0, k1_end, n_total, x, z, p, bps, every, out_t, out_y, check"

Returning = Callable[[str], list[str]]  # lines that leave the loop returning this expression


@dataclass(frozen=True)
class LoopHooks:
    """What a back end puts into the loop (lists of source lines, unindented)."""

    prologue: list[str]  # before the loop: signals defined, registers entered
    step_outputs: list[str]  # every signal at (tk, tm, x), the step's start
    record: Callable[[Returning], list[str]]  # out_t[n_rec], out_y[n_rec, :] and the NaN check (may return)
    update: list[str]  # once per step, after recording
    fresh: str  # an expression: whether the signals are current at the step's start
    stage: Callable[[str, str, str, bool], list[str]]  # (t, state array, rate array, with outputs)
    at_split: list[str]  # a step split at a breakpoint: after `tm = tb`
    leave: list[str]  # before every return
    extra_arguments: str = ""  # after ARGUMENTS
    decorator: str = DECORATOR


def fixed_step_source(order: int, hooks: LoopHooks) -> str:
    """`run_fixed_<order>` with the back end's hooks in place."""
    def returning(value: str) -> list[str]:
        return hooks.leave + [f"return {value}"]

    args = ARGUMENTS + (", " + hooks.extra_arguments if hooks.extra_arguments else "")
    body = ["nx = x.shape[0]", "ka = np.empty(nx)", "kb = np.empty(nx)", "kc = np.empty(nx)", "kd = np.empty(nx)",
            "xt = np.empty(nx)", "nb = bps.shape[0]", "eps = 1e-9 * h", *hooks.prologue,
            "jb = 0", "n_rec = 0", "countdown = k0 % every", "if countdown:", "    countdown = every - countdown",
            "for k in range(k0, k1_end):"]
    step = ["tk = t0 + k * h", "tm = tk", "while jb < nb and bps[jb] <= tk + eps:", "    if bps[jb] > tm:",
            "        tm = bps[jb]", "    jb += 1", *hooks.step_outputs,
            "if countdown == 0:", "    countdown = every", *_indent(hooks.record(returning), 1), "    n_rec += 1",
            "countdown -= 1", "if k == n_total:", *_indent(returning("k + 1, n_rec, 0"), 1),
            *hooks.update, f"fresh = {hooks.fresh}", "t_end = t0 + (k + 1) * h", "ta = tk", "while True:"]
    substep = ["split = jb < nb and bps[jb] < t_end - eps", "tb = bps[jb] if split else t_end", "hh = tb - ta",
               *_advance(order, hooks.stage), "if not split:", "    break", "jb += 1", "ta = tb", "tm = tb",
               *hooks.at_split, "fresh = False"]
    check = ["if check:", "    for i in range(nx):", "        if not math.isfinite(x[i]):",
             *_indent(returning("k + 1, n_rec, 1"), 3), "        if abs(x[i]) > 1e12:",
             *_indent(returning("k + 1, n_rec, 2"), 3)]
    lines = body + _indent(step + _indent(substep, 1) + check, 1) + returning("k1_end, n_rec, 0")
    return f"{hooks.decorator}\ndef run_fixed_{order}({args}):\n" + "\n".join(_indent(lines, 1)) + "\n"


def _advance(order: int, stage: Callable[[str, str, str, bool], list[str]]) -> list[str]:
    """Lines taking one (sub)step of length hh from (ta, x) by Runge-Kutta of this order."""
    lines = ["if fresh:", *_indent(stage("ta", "x", "ka", False), 1), "else:", *_indent(stage("ta", "x", "ka", True), 1)]

    def combine(expr: str, target: str = "xt") -> list[str]:
        return ["for i in range(nx):", f"    {target}[i] = {expr}"]

    if order == 1:
        lines += combine("x[i] + hh * ka[i]", "x")
    elif order == 2:
        lines += combine("x[i] + hh * ka[i]")
        lines += stage("ta + hh", "xt", "kb", True)
        lines += combine("x[i] + 0.5 * hh * (ka[i] + kb[i])", "x")
    elif order == 3:
        lines += combine("x[i] + 0.5 * hh * ka[i]")
        lines += stage("ta + 0.5 * hh", "xt", "kb", True)
        lines += combine("x[i] - hh * ka[i] + 2.0 * hh * kb[i]")
        lines += stage("ta + hh", "xt", "kc", True)
        lines += combine("x[i] + hh * (ka[i] + 4.0 * kb[i] + kc[i]) / 6.0", "x")
    else:
        lines += combine("x[i] + 0.5 * hh * ka[i]")
        lines += stage("ta + 0.5 * hh", "xt", "kb", True)
        lines += combine("x[i] + 0.5 * hh * kb[i]")
        lines += stage("ta + 0.5 * hh", "xt", "kc", True)
        lines += combine("x[i] + hh * kc[i]")
        lines += stage("ta + hh", "xt", "kd", True)
        lines += combine("x[i] + hh * (ka[i] + 2.0 * kb[i] + 2.0 * kc[i] + kd[i]) / 6.0", "x")
    return lines


def _indent(lines: list[str], level: int) -> list[str]:
    pad = "    " * level
    return [pad + line for line in lines]
