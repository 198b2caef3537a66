"""New VIs as File > New VI makes them: no Simulation Loop yet (the student places it, manual Step 3)."""
from __future__ import annotations

import itertools

from labpanel.engines.diagram import VI, Diagram

_untitled = itertools.count(1)


def blank_vi() -> VI:
    """An empty VI named as LabVIEW names new ones; its settings are the Configure Simulation
    Parameters dialog's defaults."""
    return VI(f"Untitled {next(_untitled)}", "", Diagram(loop_bounds=None))
