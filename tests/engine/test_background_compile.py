"""A large model under "auto" starts on its tape while numba compiles its own kernel beside it, and
switches to the compiled loop between chunks: the result is the one the compiled kernel gives, bit
for bit."""
import numpy as np

from labpanel.engines.examples import example_path
from labpanel.engines.sim import Simulation, compiler, simulate


def test_a_run_switches_to_the_compiled_kernel_mid_run_with_the_same_bits(monkeypatch):
    monkeypatch.setattr(compiler, "INTERPRET_ABOVE", 0)  # the motor counts as large: auto interprets it
    settings = dict(final_time=0.2, step_size=1e-5)
    sim = Simulation(example_path("dc_motor_fuzzy_pid"), kernel="auto", **settings)
    assert sim.model.interpreted
    chunks = sim.chunks()
    first = [next(chunks)]  # run on the tape; the compile starts beside the run from here
    assert sim.kernel_upgrade is not None
    assert sim.kernel_upgrade.wait(120) and not sim.kernel_upgrade.error
    rest = list(chunks)
    assert not sim.model.interpreted  # it switched
    t = np.concatenate([c.t for c in first + rest])
    values = np.concatenate([c.values for c in first + rest])
    compiled = simulate(example_path("dc_motor_fuzzy_pid"), kernel="compiled", **settings)
    assert np.array_equal(t, compiled.t)
    for k, name in enumerate(first[0].names):
        assert np.array_equal(values[:, k], compiled.signals[name]), name


def test_an_explicit_choice_is_kept():
    sim = Simulation(example_path("dc_motor"), kernel="interpreted", final_time=0.01)
    sim.run()
    assert sim.kernel_upgrade is None and sim.model.interpreted
