"""Engine test fixtures."""
import pytest


@pytest.fixture(params=["compiled", "interpreted"])
def both_kernels(request, monkeypatch):
    """Runs a test under the model's own compiled kernel and under the interpreter, since a student's
    model may run on either (engines.sim.compiler.compile_model)."""
    monkeypatch.setenv("LABPANEL_KERNEL", request.param)
    return request.param
