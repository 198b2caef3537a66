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
