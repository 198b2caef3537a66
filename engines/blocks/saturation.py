"""Saturation: limits a signal to [lower limit, upper limit] (a motor supply's rails)."""
from labpanel.engines.blocks.base import Modes, Param, SingleInputBlock, ZeroCrossings, register

LINEAR, UPPER, LOWER = 1, 2, 3  # held modes of each element


@register
class Saturation(SingleInputBlock):
    name = "Saturation"
    category = "Nonlinear"
    description = "Passes the input through, clipped to [lower limit, upper limit]."
    params = (Param("upper_limit", "float", 1.0, description="largest output"),
              Param("lower_limit", "float", -1.0, description="smallest output"))

    def check_consistency(self, params):
        if not params["lower_limit"] < params["upper_limit"]:
            return [("lower_limit", f"({params['lower_limit']:g}) must be below upper_limit ({params['upper_limit']:g})")]
        return []

    def pack(self, params, in_widths):
        return [float(params["lower_limit"]), float(params["upper_limit"])]

    def zero_crossings(self, params, in_widths):
        # Per element: one mode (linear, at the upper or the lower limit) and a surface per limit.
        return ZeroCrossings(modes=in_widths[0], surfaces=2 * in_widths[0])

    def n_memory(self, params, in_widths):
        return self.zero_crossings(params, in_widths).slots

    def emit_outputs(self, e, params):
        w = e.out_width(0)
        modes = Modes(e, 0, ZeroCrossings(w, 2 * w))
        lo, hi = e.p(0), e.p(1)
        for k in range(w):
            u = e.u(0, k)
            e.line(f"{e.y(0, k)} = " + modes.branch(k, f"min(max({u}, {lo}), {hi})", {UPPER: hi, LOWER: lo}, u))
            modes.choose(k, {UPPER: f"{u} > {hi}", LOWER: f"{u} < {lo}"}, LINEAR)
            modes.watch(2 * k, f"{u} - {hi}")
            modes.watch(2 * k + 1, f"{u} - {lo}")

    def icon_text(self, params):
        return f"[{params['lower_limit']:g}, {params['upper_limit']:g}]"
