"""Shared test set-up: a kernel cache inside the test session, Qt offscreen."""
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

