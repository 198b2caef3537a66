"""Quantizer: rounds a signal to a multiple of the quantization interval."""
from labpanel.engines.blocks.base import Param, SingleInputBlock, register


@register
class Quantizer(SingleInputBlock):
    name = "Quantizer"
    category = "Nonlinear"
    description = "Outputs interval * round(input / interval) (halves away from zero)."
    params = (Param("interval", "float", 0.5, min=0.0, min_exclusive=True, description="quantization interval"),)

    def pack(self, params, in_widths):
        return [float(params["interval"])]

    def emit_outputs(self, e, params):
        for k in range(e.out_width(0)):
            e.line(f"{e.y(0, k)} = {e.p(0)} * round_half_away({e.u(0, k)} / {e.p(0)})")

    kernel_helpers = ("round_half_away",)
