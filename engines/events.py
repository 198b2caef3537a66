"""A small event emitter for plain-Python models (after napari's evented models): no Qt here.

    changed = EventEmitter()
    changed.connect(view.follow)        # a bound method is held weakly: a dropped view drops out
    changed.emit(change)                # every callback, in the order connected

A callback that returns `EventEmitter.DISCONNECT` is removed (an adapter whose Qt object is gone
says so that way). Callbacks run synchronously in the emitting thread: a document is changed on
the GUI thread, so its views are too.
"""
from __future__ import annotations

import weakref
from typing import Any, Callable


class EventEmitter:
    DISCONNECT = object()

    def __init__(self) -> None:
        self._callbacks: list[Callable[[], Callable | None]] = []  # each a reference to call for the callback

    def connect(self, callback: Callable[..., Any]) -> Callable[..., Any]:
        """Call `callback(*args)` on every emit; a bound method is held by a weak reference."""
        if hasattr(callback, "__self__") and hasattr(callback, "__func__"):
            ref: Callable[[], Callable | None] = weakref.WeakMethod(callback)
        else:
            ref = (lambda cb=callback: cb)
        self._callbacks.append(ref)
        return callback

    def disconnect(self, callback: Callable[..., Any]) -> None:
        self._callbacks = [ref for ref in self._callbacks if ref() not in (None, callback)]

    def emit(self, *args: Any) -> None:
        dead = []
        for ref in list(self._callbacks):
            callback = ref()
            if callback is None or callback(*args) is EventEmitter.DISCONNECT:
                dead.append(ref)
        if dead:
            self._callbacks = [ref for ref in self._callbacks if ref not in dead]

    def __len__(self) -> int:
        return sum(1 for ref in self._callbacks if ref() is not None)
