"""The FACTS benches opened from the launcher take their DC link from the microgrid's battery bank."""
from __future__ import annotations

import pytest

from labpanel.app.launcher import Launcher


def test_a_low_bank_shows_on_the_facts_bench(qtbot) -> None:
    launcher = Launcher()
    qtbot.addWidget(launcher)
    microgrid = launcher.open_microgrid()
    qtbot.addWidget(microgrid)
    facts = launcher.open_facts_bench(2)
    qtbot.addWidget(facts)
    bank = launcher.battery_bank()
    assert microgrid.bench is bank and facts.bench.dc_source is bank.dc_bus  # one bank for both benches
    facts.advance(0.5)
    assert facts.bench.snapshot().dc_voltage == pytest.approx(bank.bank_meter.voltage(), abs=0.5)
    bank.instructor.set_soc(0.01)  # a flat bank: below the 269.4 V the source needs for 110 V (spec G3)
    facts.advance(0.5)
    assert facts.bench.snapshot().dc_voltage < 269.4
    microgrid.close()
    facts.close()
