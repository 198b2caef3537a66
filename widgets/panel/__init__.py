"""Front-panel controls and indicators in LabVIEW's manner; each has objectName == its label."""
from labpanel.widgets.panel.boolean import LED, BooleanControl, MechanicalAction, PushButton, ToggleButton
from labpanel.widgets.panel.labelled import LabelledWidget
from labpanel.widgets.panel.numeric import DataRange, NumericControl, NumericIndicator, format_number, parse_number
from labpanel.widgets.panel.ranged import KnobControl, SliderControl

__all__ = [
    "LED",
    "BooleanControl",
    "DataRange",
    "KnobControl",
    "LabelledWidget",
    "MechanicalAction",
    "NumericControl",
    "NumericIndicator",
    "PushButton",
    "SliderControl",
    "ToggleButton",
    "format_number",
    "parse_number",
]
