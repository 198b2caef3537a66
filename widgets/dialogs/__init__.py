"""Dialogs of a VI window: Configure Simulation Parameters and the Error List."""
from labpanel.widgets.dialogs.error_list import ErrorListDialog
from labpanel.widgets.dialogs.sim_params import SimulationParamsDialog

__all__ = ["ErrorListDialog", "SimulationParamsDialog"]
