"""Small VIs for tests, built as a student would wire them."""
from __future__ import annotations

from labpanel.engines.diagram import VI, Block, Diagram
from labpanel.engines.sim.params import SimulationParams


def vi_of(blocks: list[tuple], wires: list[tuple[str, str]], **sim) -> VI:
    """blocks: (id, type, params[, label]); wires: ('a.out', 'b.in')."""
    d = Diagram()
    for spec in blocks:
        block_id, kind, params = spec[:3]
        label = spec[3] if len(spec) > 3 else ""
        d.add(Block(block_id, kind, dict(params), (0.0, 0.0), label))
    for src, dst in wires:
        d.connect(src, dst)
    defaults = dict(final_time=1.0, solver="Runge-Kutta 4", step_size=1e-3)
    defaults.update(sim)
    return VI("test", "", d, simulation=SimulationParams(**defaults))


def probe(source: str, name: str = "y") -> tuple[list[tuple], list[tuple[str, str]]]:
    """An indicator named `name` on `source`."""
    return [(f"probe_{name}", "Indicator", {}, name)], [(source, f"probe_{name}.in")]
