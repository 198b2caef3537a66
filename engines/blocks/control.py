"""Control: a front-panel numeric control seen on the diagram as a terminal.

In a subsystem VI, each control is one input port of the subsystem block, named by its label.
"""
from labpanel.engines.blocks.base import BlockType, Param, register


@register
class Control(BlockType):
    name = "Control"
    category = "Utilities"
    description = "A numeric control on the front panel; its value feeds the diagram."
    panel_kind = "control"
    labelled = True
    terminal = "input"
    params = (
        Param("value", "float", 0.0, description="the control's current value"),
        Param("minimum", "float", -1e300, description="data range minimum"),
        Param("maximum", "float", 1e300, description="data range maximum"),
        Param("increment", "float", 1.0, min=0.0, description="step of the increment arrows (0: any)"),
        Param("out_of_range", "choice", "Coerce", choices=("Coerce", "Ignore"),
              description="what a value outside the data range does"),
        Param("unit", "str", "", description="unit shown on the panel"),
        Param("style", "choice", "numeric", choices=("numeric", "slider", "knob"),
              description="how the control is drawn on the panel"),
    )

    def check_consistency(self, params):
        if params["minimum"] > params["maximum"]:
            return [("minimum", f"({params['minimum']:g}) is above maximum ({params['maximum']:g}); swap them")]
        return []

    def outputs(self, params):
        return ["value"]

    def pack(self, params, in_widths):
        return [float(params["value"])]

    def emit_outputs(self, e, params):
        e.line(f"{e.y(0)} = {e.p(0)}")
