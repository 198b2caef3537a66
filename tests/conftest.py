"""Shared test set-up: Qt runs offscreen in every test."""
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# The lab notebook the app writes while tests click through procedures: never the user's own.
os.environ.setdefault("LABPANEL_NOTEBOOK", os.path.join(__import__("tempfile").mkdtemp(prefix="labpanel-test-"),
                                                        "notebook.sqlite"))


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
