"""The lab record: the student's SQLite notebook of steps done, readings noted and tables filled."""
from labpanel.engines.record.notebook import (KINDS, MODES, SCHEMA_VERSION, Entry, Notebook, NotebookError, Record,
                                              default_notebook_path)

__all__ = ["KINDS", "MODES", "SCHEMA_VERSION", "Entry", "Notebook", "NotebookError", "Record", "default_notebook_path"]
