"""The fuzzy designer (after MATLAB's ``fuzzy``): FIS, membership-function and rule editors,
rule viewer, surface viewer, `.fis` files and the hand-over of a system to a controller block."""
from labpanel.widgets.fuzzy.designer import FuzzyDesigner
from labpanel.widgets.fuzzy.document import FISDocument, new_system
from labpanel.widgets.fuzzy.handover import HandOver, HandOverError, fuzzy_blocks, hand_over

__all__ = ["FuzzyDesigner", "FISDocument", "new_system", "HandOver", "HandOverError", "fuzzy_blocks", "hand_over"]
