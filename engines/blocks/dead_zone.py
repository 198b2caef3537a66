"""Dead Zone: zero output inside [start, end], the input shifted by the zone's edge outside it."""
from labpanel.engines.blocks.base import Param, SingleInputBlock, register


@register
class DeadZone(SingleInputBlock):
    name = "Dead Zone"
    category = "Nonlinear"
    description = "Outputs 0 for inputs in [start, end], input - end above it and input - start below it."
    params = (Param("start", "float", -0.5, description="lower edge of the dead zone"),
              Param("end", "float", 0.5, description="upper edge of the dead zone"))

    def check_consistency(self, params):
        if params["start"] > params["end"]:
            return [("start", f"({params['start']:g}) must not be above end ({params['end']:g})")]
        return []

    def pack(self, params, in_widths):
        return [float(params["start"]), float(params["end"])]

    def emit_outputs(self, e, params):
        for k in range(e.out_width(0)):
            u = e.u(0, k)
            e.line(f"{e.y(0, k)} = {u} - {e.p(1)} if {u} > {e.p(1)} else ({u} - {e.p(0)} if {u} < {e.p(0)} else 0.0)")
