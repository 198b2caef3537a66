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
