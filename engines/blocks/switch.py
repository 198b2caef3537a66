"""Switch: passes the first input or the third, chosen by the middle (control) input."""
from labpanel.engines.blocks.base import BlockType, Param, common_width, register

CRITERIA = ("u2 >= Threshold", "u2 > Threshold", "u2 ~= 0")


@register
class Switch(BlockType):
    name = "Switch"
    category = "Nonlinear"
    description = "Outputs input 1 when the control input meets the criterion, otherwise input 3."
    params = (Param("criteria", "choice", CRITERIA[0], choices=CRITERIA, structural=True,
                    description="when input 1 is passed"),
              Param("threshold", "float", 0.0, description="threshold the control input is compared with"))

    def inputs(self, params):
        return ["in1", "control", "in3"]

    def outputs(self, params):
        return ["out"]

    def output_widths(self, params, in_widths):
        return [common_width([in_widths[0], in_widths[2]])]

    def pack(self, params, in_widths):
        return [float(params["threshold"])]

    def emit_outputs(self, e, params):
        test = {CRITERIA[0]: f"{e.u(1)} >= {e.p(0)}", CRITERIA[1]: f"{e.u(1)} > {e.p(0)}",
                CRITERIA[2]: f"{e.u(1)} != 0.0"}[params["criteria"]]
        for k in range(e.out_width(0)):
            e.line(f"{e.y(0, k)} = {e.u(0, k)} if {test} else {e.u(2, k)}")
