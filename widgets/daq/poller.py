"""Device I/O off the GUI thread: a Python thread does the work, a queue carries results, a timer delivers them.

    poller = Poller(read_once, period=0.05, on_value=show, on_error=say)   # read_once runs on the thread
    poller.start(); ...; poller.stop()
    run_in_thread(connect, on_done=show_tree, on_error=say)                # one call, result on the GUI thread

The device layer never sees Qt: `read_once` and the job are plain callables; their results and
the messages of the exceptions they raise travel through a `queue.Queue`, drained by a `QTimer`
on the GUI thread, so every callback runs on the GUI thread and no traceback reaches a dialog.
"""
from __future__ import annotations

import queue
import threading
from typing import Any, Callable

from PySide6.QtCore import QObject, QTimer

DRAIN_MS = 30


def error_text(exc: BaseException) -> str:
    """One line for a dialog: the hardware layer's message, or the exception's type and text."""
    from labpanel.hardware.errors import HardwareError

    if isinstance(exc, (HardwareError, ValueError, ConnectionError, TimeoutError)):
        return str(exc) or type(exc).__name__
    return f"{type(exc).__name__}: {exc}"


class _Drain(QObject):
    def __init__(self, parent: QObject | None, on_item: Callable[[str, Any], None]) -> None:
        super().__init__(parent)
        self.queue: queue.Queue[tuple[str, Any]] = queue.Queue()
        self._on_item = on_item
        self.timer = QTimer(self)
        self.timer.setInterval(DRAIN_MS)
        self.timer.timeout.connect(self.drain)

    def drain(self) -> None:
        while True:
            try:
                kind, payload = self.queue.get_nowait()
            except queue.Empty:
                return
            self._on_item(kind, payload)


class Poller(QObject):
    """Calls `work()` every `period` seconds on a worker thread; delivers values and errors on the GUI thread.

    `commands` (a queue) lets the GUI hand the worker things to do between reads (writes to an
    output): `poller.submit(fn)` runs `fn()` on the worker thread; its error, if any, comes back
    through `on_error`.
    """

    def __init__(self, work: Callable[[], Any], *, period: float = 0.05,
                 on_value: Callable[[Any], None] | None = None, on_error: Callable[[str], None] | None = None,
                 setup: Callable[[], None] | None = None, teardown: Callable[[], None] | None = None,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._work, self._period = work, period
        self._setup, self._teardown = setup, teardown
        self.on_value, self.on_error = on_value, on_error
        self._drain = _Drain(self, self._deliver)
        self._commands: queue.Queue[Callable[[], Any]] = queue.Queue()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.reads = 0

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def start(self) -> None:
        if self.running:
            return
        self._stop.clear()
        self._thread = threading.Thread(target=self._loop, name="labpanel-poller", daemon=True)
        self._thread.start()
        self._drain.timer.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout)
            self._thread = None
        self._drain.drain()
        self._drain.timer.stop()

    def submit(self, job: Callable[[], Any]) -> None:
        self._commands.put(job)

    def _loop(self) -> None:
        q = self._drain.queue
        try:
            if self._setup is not None:
                self._setup()
        except Exception as exc:  # reported, never raised into Qt
            q.put(("error", error_text(exc)))
            return
        try:
            while not self._stop.is_set():
                while True:
                    try:
                        job = self._commands.get_nowait()
                    except queue.Empty:
                        break
                    try:
                        job()
                    except Exception as exc:
                        q.put(("error", error_text(exc)))
                try:
                    q.put(("value", self._work()))
                except Exception as exc:
                    q.put(("error", error_text(exc)))
                self._stop.wait(self._period)
        finally:
            if self._teardown is not None:
                try:
                    self._teardown()
                except Exception as exc:
                    q.put(("error", error_text(exc)))

    def _deliver(self, kind: str, payload: Any) -> None:
        if kind == "value":
            self.reads += 1
            if self.on_value is not None:
                self.on_value(payload)
        elif self.on_error is not None:
            self.on_error(payload)


_LIVE: set["_OneShot"] = set()  # one-shot jobs without a parent stay alive until delivered


class _OneShot(QObject):
    def __init__(self, job, on_done, on_error, parent) -> None:
        super().__init__(parent)
        _LIVE.add(self)
        self._on_done, self._on_error = on_done, on_error
        self._drain = _Drain(self, self._deliver)
        self._drain.timer.start()
        self.finished = False
        threading.Thread(target=self._run, args=(job,), name="labpanel-job", daemon=True).start()

    def _run(self, job) -> None:
        try:
            self._drain.queue.put(("value", job()))
        except Exception as exc:
            self._drain.queue.put(("error", error_text(exc)))

    def _deliver(self, kind: str, payload: Any) -> None:
        self._drain.timer.stop()
        self.finished = True
        _LIVE.discard(self)
        callback = self._on_done if kind == "value" else self._on_error
        if callback is not None:
            callback(payload)
        self.deleteLater()


def run_in_thread(job: Callable[[], Any], on_done: Callable[[Any], None] | None = None,
                  on_error: Callable[[str], None] | None = None, parent: QObject | None = None) -> QObject:
    """Run `job()` once on a worker thread; its result (or error message) arrives on the GUI thread."""
    return _OneShot(job, on_done, on_error, parent)
