"""Small VIs for the controller tests, and the speed-control examples with extra probes."""
from __future__ import annotations

from labpanel.engines.diagram import VI, Block, Diagram, load
from labpanel.engines.examples import FOLDER, example_path
from labpanel.engines.sim.params import SimulationParams


def vi_of(blocks: list[tuple], wires: list[tuple[str, str]], **sim) -> VI:
    """blocks: (id, type, params[, label]); wires: ('a.out', 'b.in'). Subsystem paths resolve in the examples."""
    d = Diagram()
    for spec in blocks:
        block_id, kind, params = spec[:3]
        d.add(Block(block_id, kind, dict(params), (0.0, 0.0), spec[3] if len(spec) > 3 else ""))
    for src, dst in wires:
        d.connect(src, dst)
    settings = dict(final_time=1.0, solver="Runge-Kutta 4", step_size=1e-3)
    settings.update(sim)
    vi = VI("test", "", d, simulation=SimulationParams(**settings))
    vi.path = FOLDER / "test_only.lpvi"  # never saved; subsystems and .fis files resolve beside the examples
    return vi


def example_with_probes(name: str, probes: dict[str, str]) -> VI:
    """A built-in example with a chart recording each source ('block.port') under its probe name."""
    vi = load(example_path(name))
    vi.diagram.add(Block("probes", "Chart", {"traces": list(probes)}, (0.0, 0.0), "Probes"))
    for trace, source in probes.items():
        vi.diagram.connect(source, f"probes.{trace}")
    return vi
