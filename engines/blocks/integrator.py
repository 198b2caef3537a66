"""Integrator: the continuous state of the model, with an initial condition and optional limits."""
import math

from labpanel.engines.blocks.base import Param, SingleInputBlock, register


@register
class Integrator(SingleInputBlock):
    name = "Integrator"
    category = "Continuous Linear Systems"
    description = ("Integrates its input over time from the initial condition. With limits on, the "
                   "output stays within [lower limit, upper limit] and integration stops at a limit.")
    direct_feedthrough = False
    params = (
        Param("initial_condition", "float", 0.0, description="output at the initial time"),
        Param("limited", "bool", False, structural=True, description="hold the output within the limits"),
        Param("upper_limit", "float", math.inf, allow_infinite=True, description="upper limit (when limited)"),
        Param("lower_limit", "float", -math.inf, allow_infinite=True, description="lower limit (when limited)"),
    )

    def check_consistency(self, params):
        if params["limited"] and not params["lower_limit"] < params["upper_limit"]:
            return [("lower_limit", f"({params['lower_limit']:g}) must be below upper_limit ({params['upper_limit']:g})")]
        return []

    def default_output_widths(self, params):
        return [1]

    def n_states(self, params, in_widths):
        return in_widths[0] if in_widths else 1

    def initial_states(self, params, in_widths):
        x0 = float(params["initial_condition"])
        if params["limited"]:
            x0 = min(max(x0, float(params["lower_limit"])), float(params["upper_limit"]))
        return [x0] * self.n_states(params, in_widths)

    def pack(self, params, in_widths):
        return [float(params["lower_limit"]), float(params["upper_limit"])]

    def emit_outputs(self, e, params):
        for k in range(e.out_width(0)):
            if params["limited"]:
                e.line(f"{e.y(0, k)} = min(max({e.x(k)}, {e.p(0)}), {e.p(1)})")
            else:
                e.line(f"{e.y(0, k)} = {e.x(k)}")

    def emit_derivatives(self, e, params):
        for k in range(e.out_width(0)):
            if params["limited"]:
                # At a limit, integration stops while the input pushes further out.
                e.line(f"{e.dx(k)} = 0.0 if ({e.x(k)} >= {e.p(1)} and {e.u(0, k)} > 0.0) or "
                       f"({e.x(k)} <= {e.p(0)} and {e.u(0, k)} < 0.0) else {e.u(0, k)}")
            else:
                e.line(f"{e.dx(k)} = {e.u(0, k)}")

    def emit_update(self, e, params):
        if params["limited"]:
            for k in range(e.out_width(0)):
                e.line(f"{e.x(k)} = min(max({e.x(k)}, {e.p(0)}), {e.p(1)})")

    def icon_text(self, params):
        return "∫ dt"
