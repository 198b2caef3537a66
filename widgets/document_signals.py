"""The Qt side of a VI document: its plain-Python events as Qt signals, for one view.

Each view makes its own adapter as its child, so the connections end with the view:

    signals = DocumentSignals(document, parent=self)
    signals.changed.connect(self.follow)          # follow(change: engines.diagram.document.Change)
    signals.modifiedChanged.connect(...)          # bool
    signals.historyChanged.connect(...)           # the undo history moved (texts, can undo/redo)
"""
from __future__ import annotations

import shiboken6
from PySide6.QtCore import QObject, Signal

from labpanel.engines.diagram.document import VIDocument
from labpanel.engines.events import EventEmitter


class DocumentSignals(QObject):
    changed = Signal(object)
    modifiedChanged = Signal(bool)
    historyChanged = Signal()

    def __init__(self, document: VIDocument, parent: QObject | None = None):
        super().__init__(parent)
        self.document = document
        # Plain callbacks holding this adapter: once Qt has deleted it (its view closed) they drop out.
        document.changed.connect(self._forwarder(self.changed))
        document.modified_changed.connect(self._forwarder(self.modifiedChanged))
        document.history_changed.connect(self._forwarder(self.historyChanged))

    def _forwarder(self, signal):
        adapter = self

        def forward(*args):
            if not shiboken6.isValid(adapter):
                return EventEmitter.DISCONNECT
            signal.emit(*args)
            return None

        return forward
