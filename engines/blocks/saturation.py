"""Saturation: limits a signal to [lower limit, upper limit] (a motor supply's rails)."""
from labpanel.engines.blocks.base import Param, SingleInputBlock, register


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

    def emit_outputs(self, e, params):
        for k in range(e.out_width(0)):
            e.line(f"{e.y(0, k)} = min(max({e.u(0, k)}, {e.p(0)}), {e.p(1)})")

    def icon_text(self, params):
        return f"[{params['lower_limit']:g}, {params['upper_limit']:g}]"
