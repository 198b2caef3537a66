"""Indicator: a front-panel numeric indicator; its signal is recorded under its label.

In a subsystem VI, each indicator is one output port of the subsystem block, named by its label.
"""
from labpanel.engines.blocks.base import BlockType, Param, register


@register
class Indicator(BlockType):
    name = "Indicator"
    category = "Utilities"
    description = "A numeric indicator on the front panel showing the signal wired to it."
    panel_kind = "indicator"
    labelled = True
    terminal = "output"
    params = (Param("unit", "str", "", description="unit shown on the panel"),)

    def inputs(self, params):
        return ["in"]
