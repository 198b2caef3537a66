"""The compiled form: the kernel generator's contract, and equality with FIS.evaluate."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit
from numba.core.runtime import _nrt_python, rtsys

from labpanel.engines.fuzzy import speed_controller, fuzzy_pid
from labpanel.engines.fuzzy.compiled import (
    CompiledFIS, LookupTableFIS, evaluate_packed, evaluate_packed_batch, evaluate_table, pack, packed_flags, work_size,
)
from fuzzy_strategies import input_batches, systems


@njit   # not cached: a cached caller would keep an old evaluate_packed (see compiled.ABI_TAG)
def kernel_like(packed, X, work):
    """What the simulation kernel does: fixed buffers, one call per step, from inside njit."""
    x = np.empty(X.shape[1])
    y = np.empty(8)
    total = 0.0
    for n in range(X.shape[0]):
        for i in range(X.shape[1]):
            x[i] = X[n, i]
        evaluate_packed(packed, x, y, work)
        total += y[0]
    return total


@pytest.mark.slow
@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_compiled_equals_exact_on_random_systems(data):
    fis = data.draw(systems())
    X = data.draw(input_batches(fis, n=8))
    packed = pack(fis)
    assert packed.dtype == np.float64 and packed.ndim == 1
    work = np.full(work_size(packed), np.nan)        # garbage in the scratch buffer must not matter
    exact = fis.evaluate(X)
    for n, row in enumerate(X):
        y = np.full(fis.n_outputs, np.nan)
        evaluate_packed(packed, row, y, work)
        np.testing.assert_allclose(y, exact[n], rtol=1e-12, atol=1e-12)
        assert packed_flags(work) == (int(exact.clipped[n].sum()), int(exact.no_rule_fired[n].sum()))
    Y = np.empty((len(X), fis.n_outputs))
    evaluate_packed_batch(packed, X, Y, work)
    np.testing.assert_allclose(Y, exact, rtol=1e-12, atol=1e-12)


def test_builtin_systems_compiled_equal_exact_on_a_dense_grid():
    g = np.linspace(-1.2, 1.2, 97)
    X = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
    for fis in (speed_controller(), fuzzy_pid()):
        for method in ("centroid", "bisector", "mom", "som", "lom"):
            f = fis.replace(defuzz_method=method)
            np.testing.assert_allclose(CompiledFIS(f)(X), f.evaluate(X), rtol=1e-12, atol=1e-12)


def test_callable_from_another_njit_function():
    fis = speed_controller()
    packed = pack(fis)
    X = np.random.default_rng(3).uniform(-1, 1, (50, 2))
    total = kernel_like(packed, X, np.zeros(work_size(packed)))
    assert total == pytest.approx(float(np.sum(fis.evaluate(X)[:, 0])), abs=1e-10)


@njit
def steps(packed, X, x, y, work):
    for n in range(X.shape[0]):
        for i in range(x.shape[0]):
            x[i] = X[n, i]
        evaluate_packed(packed, x, y, work)


def test_no_allocation_per_call():
    fis = fuzzy_pid()
    packed = pack(fis)
    x, y, work = np.zeros(2), np.zeros(3), np.zeros(work_size(packed))

    def allocations(n_steps):
        X = np.random.default_rng(n_steps).uniform(-1.5, 1.5, (n_steps, 2))
        steps(packed, X, x, y, work)
        _nrt_python.memsys_enable_stats()
        try:
            before = rtsys.get_allocation_stats()
            steps(packed, X, x, y, work)
            after = rtsys.get_allocation_stats()
        finally:
            _nrt_python.memsys_disable_stats()
        return after.alloc - before.alloc, after.mi_alloc - before.mi_alloc

    # Only the Python-to-numba boundary allocates (wrapping the arrays), once per Python call,
    # however many evaluations run inside.
    assert allocations(1) == allocations(1000)


def test_one_compiled_function_serves_every_fis():
    evaluate_packed(pack(speed_controller()), np.zeros(2), np.zeros(1), np.zeros(work_size(speed_controller())))
    signatures = len(evaluate_packed.signatures)
    for fis in (fuzzy_pid(), speed_controller().replace(num_samples=33, defuzz_method="mom")):
        packed = pack(fis)
        evaluate_packed(packed, np.zeros(2), np.zeros(fis.n_outputs), np.zeros(work_size(fis)))
    assert len(evaluate_packed.signatures) == signatures


def test_bad_buffers_are_refused_not_overrun():
    packed = pack(fuzzy_pid())
    with pytest.raises(ValueError, match="work is too short"):
        evaluate_packed(packed, np.zeros(2), np.zeros(3), np.zeros(work_size(packed) - 1))
    with pytest.raises(ValueError, match="shorter than"):
        evaluate_packed(packed, np.zeros(2), np.zeros(2), np.zeros(work_size(packed)))
    with pytest.raises(ValueError, match="not a packed FIS"):
        evaluate_packed(np.zeros(40), np.zeros(2), np.zeros(3), np.zeros(100))
    with pytest.raises(ValueError, match="work_size"):
        work_size(np.zeros(3))


def test_clipping_and_no_rule_flags_in_the_work_buffer():
    fis = speed_controller()
    packed, work, y = pack(fis), np.zeros(work_size(fis)), np.zeros(1)
    evaluate_packed(packed, np.array([5.0, -0.1]), y, work)
    assert packed_flags(work) == (1, 0)
    assert y[0] == pytest.approx(fis.evaluate([1.0, -0.1])[0], abs=1e-12)


def test_lookup_table_reports_its_error_and_interpolates():
    fis = speed_controller()
    coarse, fine = LookupTableFIS(fis, 9), LookupTableFIS(fis, 65)
    assert fine.max_error[0] < coarse.max_error[0]
    worst = fine.max_error_at[0]
    assert abs(fine.evaluate(worst)[0] - fis.evaluate(worst)[0]) == pytest.approx(fine.max_error[0], abs=1e-12)
    X = np.random.default_rng(0).uniform(-1, 1, (500, 2))
    err = np.abs(fine.evaluate(X) - fis.evaluate(X)).max()
    assert err <= 2 * fine.max_error[0] + 1e-12
    # on the grid nodes the table is exact
    nodes = np.array([[-1, -1], [0, 0], [0.25, -0.5], [1, 1]])
    np.testing.assert_allclose(fine.evaluate(nodes), fis.evaluate(nodes), atol=1e-12)
    packed, y = fine.pack(), np.zeros(1)
    for row in X[:50]:
        evaluate_table(packed, row, y)
        assert y[0] == pytest.approx(fine.evaluate(row)[0], abs=1e-12)
    multi = LookupTableFIS(fuzzy_pid(), 17)
    assert multi.max_error.shape == (3,) and multi.table.shape == (17, 17, 3)
