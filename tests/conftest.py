"""Shared test set-up: Qt runs offscreen in every test; settings and data go to a temporary folder."""
import os
import tempfile

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# Never the developer's own settings or data (the kernel cache is shared: it only speeds runs up).
_private = tempfile.mkdtemp(prefix="labpanel-tests-")
os.environ["LABPANEL_CONFIG_DIR"] = os.path.join(_private, "config")
os.environ["LABPANEL_DATA_DIR"] = os.path.join(_private, "data")


from hypothesis import settings  # noqa: E402

# The same examples on every run, so CI is reproducible; `--hypothesis-seed` still explores others.
settings.register_profile("labpanel", derandomize=True)
settings.load_profile("labpanel")


import sys  # noqa: E402

import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def no_procedure_session_left_behind():
    """A test that opened an experiment from the launcher started a procedure session; it ends with the test,
    so its pane does not appear in the windows of the next test."""
    yield
    module = sys.modules.get("labpanel.app.procedure_session")
    if module is not None and module.ProcedureSession.active is not None:
        module.ProcedureSession.active.close()
