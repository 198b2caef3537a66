"""The configuration explorer, after NI MAX: My System's devices and Remote Systems' FieldPoint controllers.

    explorer = ConfigurationExplorer(vi=current_vi)   # vi: where "Add to VI" puts I/O points
    explorer.create_fieldpoint("127.0.0.1", 5020)     # as right-click Remote Systems > Create New > FieldPoint Ethernet
    explorer.pointAdded.connect(window.refresh)       # (Placed) after Add to VI

The tree: My System > Devices and Interfaces (from discovery, with the one-line note when NI-DAQmx
is missing) and Remote Systems > each controller > its modules > their channels (read through
FieldPointClient on a worker thread). Selecting a channel opens its test panel: live value
(polled on a worker thread; stale values shown as stale) and, for outputs, a value to write.
A channel can be dragged out (MIME type `POINT_MIME`, JSON {host, port, point, input, unit}) or
added to the VI with "Add to VI", where it becomes a FieldPoint block and a panel object.
"""
from __future__ import annotations

import json
import time
from typing import Any

from PySide6.QtCore import QMimeData, QPoint, Qt, Signal
from PySide6.QtGui import QAction
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QFormLayout, QHBoxLayout, QLabel, QLineEdit, QMenu,
                               QPushButton, QSpinBox, QSplitter, QStackedWidget, QTextBrowser, QTreeWidget,
                               QTreeWidgetItem, QVBoxLayout, QWidget)

from labpanel.engines.diagram import VI
from labpanel.widgets.daq.placement import Placed, add_fieldpoint_block
from labpanel.widgets.daq.poller import Poller, run_in_thread
from labpanel.widgets.panel import LED, NumericIndicator, ToggleButton, parse_number

POINT_MIME = "application/x-labpanel-fieldpoint-point"
ROLE = Qt.ItemDataRole.UserRole
DEFAULT_PORT = 5020


def decode_point_mime(mime: QMimeData) -> dict[str, Any] | None:
    """The I/O point a drag carries ({host, port, point, input, unit}), or None if it carries none."""
    if not mime.hasFormat(POINT_MIME):
        return None
    return json.loads(bytes(mime.data(POINT_MIME)).decode("utf-8"))


def channel_display_name(channel: int) -> str:
    """A FieldPoint channel as LabVIEW and MAX name it ("Channel 0"); the I/O point stays "...@slot/ch0"."""
    return f"Channel {channel}"


class FieldPointAddressDialog(QDialog):
    """Create New > FieldPoint Ethernet: the controller's IP address and Modbus/TCP port."""

    def __init__(self, parent: QWidget | None = None, host: str = "127.0.0.1", port: int = DEFAULT_PORT) -> None:
        super().__init__(parent)
        self.setWindowTitle("Create New: FieldPoint Ethernet")
        self.setObjectName("FieldPoint Ethernet")
        form = QFormLayout(self)
        self.host = QLineEdit(host, objectName="IP address")
        self.port = QSpinBox(objectName="Port")
        self.port.setRange(1, 65535)
        self.port.setValue(port)
        form.addRow("IP address", self.host)
        form.addRow("Port", self.port)
        form.addRow(QLabel("The simulated controller listens on 127.0.0.1:5020; a real cFP-180x on port 502."))
        self.error = QLabel("", objectName="Address error")
        self.error.setStyleSheet("color: #b00000;")
        form.addRow(self.error)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        form.addRow(self.buttons)

    def accept(self) -> None:
        text = self.host.text().strip()
        parts = text.split(".")
        if not text or (all(p.isdigit() for p in parts) and (len(parts) != 4 or any(int(p) > 255 for p in parts))):
            self.error.setText(f"{text!r} is not an IP address; write four numbers 0-255, e.g. 192.168.1.10")
            return
        super().accept()


class RemoteSystem:
    """One FieldPoint controller in the tree: its client and what it reported."""

    def __init__(self, host: str, port: int) -> None:
        from labpanel.hardware.fieldpoint.client import FieldPointClient

        self.host, self.port = host, port
        self.client = FieldPointClient(host, port)
        self.modules: dict[int, Any] = {}

    @property
    def name(self) -> str:
        return f"cFP @ {self.host}:{self.port}"

    def load(self) -> dict[int, Any]:
        """On a worker thread: connect and read the backplane (raises the client's one-line error)."""
        self.client.connect()
        self.modules = self.client.modules()
        return self.modules


class ChannelTestPanel(QWidget):
    """Live value of one FieldPoint channel (worker-thread polling) and, for outputs, a value to write."""

    addRequested = Signal()

    def __init__(self, system: RemoteSystem, point: str, module: Any, parent: QWidget | None = None,
                 period: float = 0.1) -> None:
        super().__init__(parent)
        self.setObjectName("Channel test panel")
        self.system, self.point, self.module = system, point, module
        self.last = None  # the last PointValue shown
        layout = QVBoxLayout(self)
        short = point.rsplit("/ch", 1)
        title = f"{channel_display_name(int(short[1]))} ({point})" if len(short) == 2 and short[1].isdigit() else point
        layout.addWidget(QLabel(f"<b>{title}</b> — {module.model}: {module.description}"))
        unit = module.ranges[module.default_range].unit if module.analog else ""
        self.unit = unit
        row = QHBoxLayout()
        layout.addLayout(row)
        if module.analog:
            self.value_display: QWidget = NumericIndicator("Value", unit=unit)
        else:
            self.value_display = LED("Value")
        row.addWidget(self.value_display)
        row.addStretch(1)
        self.state = QLabel("", objectName="Channel state")
        layout.addWidget(self.state)
        self.write_edit = self.write_button = self.toggle = None
        if not module.is_input:
            write_row = QHBoxLayout()
            layout.addLayout(write_row)
            if module.analog:
                rng = module.ranges[module.default_range]
                self.write_edit = QLineEdit(objectName="Write value")
                self.write_edit.setPlaceholderText(f"{rng.low:g} to {rng.high:g} {rng.unit}")
                self.write_edit.returnPressed.connect(self.write)
                write_row.addWidget(QLabel("Set to"))
                write_row.addWidget(self.write_edit)
            else:
                self.toggle = ToggleButton("Set line")
                write_row.addWidget(self.toggle)
            self.write_button = QPushButton("Write", objectName="Write")
            self.write_button.clicked.connect(self.write)
            write_row.addWidget(self.write_button)
            write_row.addStretch(1)
        self.message = QLabel("", objectName="Channel message")
        self.message.setWordWrap(True)
        layout.addWidget(self.message)
        self.add_button = QPushButton("Add to VI", objectName="Add to VI")
        self.add_button.setToolTip("Put this I/O point on the VI's diagram as a FieldPoint block, with its panel object")
        self.add_button.clicked.connect(self.addRequested)
        layout.addWidget(self.add_button, 0, Qt.AlignmentFlag.AlignLeft)
        layout.addStretch(1)
        self.poller = Poller(lambda: system.client.read(point), period=period, on_value=self._show,
                             on_error=self._error, parent=self)

    def start(self) -> None:
        self.poller.start()

    def stop(self) -> None:
        self.poller.stop()

    def _show(self, reading) -> None:
        self.last = reading
        if reading.value is not None:
            self.value_display.setValue(float(reading.value) if self.module.analog else bool(reading.value))
        if reading.stale:
            when = time.strftime("%H:%M:%S", time.localtime(reading.timestamp)) if reading.timestamp else "never"
            self.state.setText(f"STALE: the controller does not answer; last value read at {when}")
            self.state.setStyleSheet("color: #a05000; font-weight: bold;")
        elif reading.fault:
            self.state.setText(f"Fault: {reading.fault}")
            self.state.setStyleSheet("color: #b00000;")
        else:
            self.state.setText(f"live, read at {time.strftime('%H:%M:%S', time.localtime(reading.timestamp))}")
            self.state.setStyleSheet("color: #006000;")

    def _error(self, message: str) -> None:
        self.message.setText(message)
        self.message.setStyleSheet("color: #b00000;")

    def write(self) -> None:
        if self.module.analog:
            value = parse_number(self.write_edit.text(), self.unit)
            if value is None:
                self._error(f"{self.write_edit.text()!r} is not a number")
                return
        else:
            value = bool(self.toggle.value())
        self.message.setText(f"sent {value:g}; Value above reads it back" if isinstance(value, float)
                             else f"sent {value}; Value above reads it back")
        self.message.setStyleSheet("")

        def job(point=self.point, value=value):
            self.system.client.write(point, value)
            # the next poll shows the read-back value

        self.poller.submit(job)


class _Tree(QTreeWidget):
    """The explorer's tree; channels can be dragged out as I/O points."""

    def mimeData(self, items):  # noqa: N802 (Qt override)
        mime = QMimeData()
        for item in items:
            info = item.data(0, ROLE)
            if isinstance(info, dict) and info.get("kind") == "channel":
                payload = {k: info[k] for k in ("host", "port", "point", "input", "unit")}
                mime.setData(POINT_MIME, json.dumps(payload).encode("utf-8"))
                mime.setText(info["point"])
                break
        return mime

    def mimeTypes(self):  # noqa: N802 (Qt override)
        return [POINT_MIME, "text/plain"]


class ConfigurationExplorer(QWidget):
    """My System and Remote Systems, a details pane, and a test panel for the selected channel."""

    pointAdded = Signal(object)  # Placed
    systemReady = Signal(object)  # RemoteSystem, once its modules are listed

    def __init__(self, vi: VI | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Configuration Explorer")
        self.setObjectName("Configuration Explorer")
        self.resize(860, 520)
        self.vi = vi
        self.systems: list[RemoteSystem] = []
        self.test_panel: ChannelTestPanel | None = None
        self.last_placed: Placed | None = None
        layout = QVBoxLayout(self)
        splitter = QSplitter(self)
        layout.addWidget(splitter, 1)
        self.tree = _Tree()
        self.tree.setObjectName("Configuration tree")
        self.tree.setHeaderLabels(["Configuration"])
        self.tree.setDragEnabled(True)
        self.tree.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.tree.customContextMenuRequested.connect(self._context_menu)
        self.tree.currentItemChanged.connect(self._selected)
        splitter.addWidget(self.tree)
        self.pane = QStackedWidget()
        self.details = QTextBrowser(objectName="Details")
        self.pane.addWidget(self.details)
        splitter.addWidget(self.pane)
        splitter.setSizes([320, 540])
        self.status = QLabel("", objectName="Explorer status")
        self.status.setWordWrap(True)
        layout.addWidget(self.status)
        self.my_system = QTreeWidgetItem(["My System"])
        self.devices_item = QTreeWidgetItem(["Devices and Interfaces"])
        self.my_system.addChild(self.devices_item)
        self.remote = QTreeWidgetItem(["Remote Systems"])
        self.remote.setData(0, ROLE, {"kind": "remote"})
        self.tree.addTopLevelItems([self.my_system, self.remote])
        self.tree.expandAll()
        self.devices: list = []
        self.driver_note: str | None = None
        self.devices_listed = False
        self._jobs = [run_in_thread(self._list_devices, self._devices_found, self._say_error, parent=self)]
        self.details.setHtml("<h3>Configuration Explorer</h3><p>Right-click <b>Remote Systems</b> and choose "
                             "Create New &gt; FieldPoint Ethernet to add a Compact FieldPoint controller.</p>")

    # -- My System ------------------------------------------------------------------------------
    @staticmethod
    def _list_devices():
        from labpanel.hardware.discovery import driver_note, list_devices

        return list_devices(), driver_note()

    def _devices_found(self, found) -> None:
        self.devices, self.driver_note = found
        for info in self.devices:
            kind = "simulated" if info.simulated else "NI-DAQmx"
            item = QTreeWidgetItem([f'{info.name}  "{info.product_type}" ({kind})'])
            item.setData(0, ROLE, {"kind": "device", "name": info.name})
            self.devices_item.addChild(item)
        if self.driver_note:
            note = QTreeWidgetItem([self.driver_note])
            note.setData(0, ROLE, {"kind": "note"})
            note.setForeground(0, Qt.GlobalColor.darkYellow)
            note.setToolTip(0, self.driver_note)
            self.my_system.addChild(note)
        self.tree.expandAll()
        self.devices_listed = True

    # -- Remote Systems --------------------------------------------------------------------------
    def _context_menu(self, pos: QPoint) -> None:
        item = self.tree.itemAt(pos)
        menu = self.context_menu_for(item)
        if menu is not None:
            menu.exec(self.tree.viewport().mapToGlobal(pos))  # codegen-ok: Qt event loop, not Python exec

    def context_menu_for(self, item: QTreeWidgetItem | None) -> QMenu | None:
        """The right-click menu of a tree item (Remote Systems: Create New > FieldPoint Ethernet...)."""
        info = item.data(0, ROLE) if item is not None else None
        if not isinstance(info, dict):
            return None
        menu = QMenu(self)
        if info["kind"] == "remote":
            create = menu.addMenu("Create New")
            action = QAction("FieldPoint Ethernet...", create)
            action.setObjectName("FieldPoint Ethernet")
            action.triggered.connect(self.ask_fieldpoint)
            create.addAction(action)
        elif info["kind"] == "channel":
            action = QAction("Add to VI", menu)
            action.triggered.connect(lambda: self.add_to_vi(item))
            menu.addAction(action)
        elif info["kind"] == "system":
            action = QAction("Refresh", menu)
            action.triggered.connect(lambda: self._load_system(info["system"], item))
            menu.addAction(action)
        else:
            return None
        return menu

    def ask_fieldpoint(self) -> FieldPointAddressDialog:
        dialog = FieldPointAddressDialog(self)
        dialog.accepted.connect(lambda: self.create_fieldpoint(dialog.host.text().strip(), dialog.port.value()))
        dialog.open()
        self.address_dialog = dialog
        return dialog

    def create_fieldpoint(self, host: str, port: int) -> RemoteSystem:
        """Add a controller under Remote Systems and list its modules (on a worker thread)."""
        system = RemoteSystem(host, int(port))
        self.systems.append(system)
        item = QTreeWidgetItem([system.name + "  (connecting...)"])
        item.setData(0, ROLE, {"kind": "system", "system": system})
        self.remote.addChild(item)
        self.remote.setExpanded(True)
        self._load_system(system, item)
        return system

    def _load_system(self, system: RemoteSystem, item: QTreeWidgetItem) -> None:
        def done(modules, system=system, item=item):
            item.takeChildren()
            item.setText(0, system.name)
            for slot, module in sorted(modules.items()):
                m_item = QTreeWidgetItem([f"{module.model} @ slot {slot}"])
                m_item.setData(0, ROLE, {"kind": "module", "slot": slot, "module": module, "system": system})
                item.addChild(m_item)
                unit = module.ranges[module.default_range].unit if module.analog else ""
                for ch in range(module.channels):
                    point = f"{module.model}@{slot}/ch{ch}"
                    c_item = QTreeWidgetItem([channel_display_name(ch)])
                    c_item.setToolTip(0, f"{channel_display_name(ch)} of {module.model} in slot {slot}; "
                                         f"I/O point {point}")
                    c_item.setData(0, ROLE, {"kind": "channel", "point": point, "module": module, "system": system,
                                             "host": system.host, "port": system.port, "input": module.is_input,
                                             "unit": unit})
                    c_item.setFlags(c_item.flags() | Qt.ItemFlag.ItemIsDragEnabled)
                    m_item.addChild(c_item)
            item.setExpanded(True)
            self.status.setText(f"{system.name}: {len(modules)} module(s)")
            self.systemReady.emit(system)

        def failed(message, system=system, item=item):
            item.setText(0, f"{system.name}  (not reachable)")
            self._say_error(message)

        self._jobs.append(run_in_thread(system.load, done, failed, parent=self))

    # -- selection and test panel ---------------------------------------------------------------
    def find_item(self, text_path: list[str]) -> QTreeWidgetItem | None:
        """The item reached by its texts from the top (a prefix of each text suffices)."""
        items = [self.tree.topLevelItem(i) for i in range(self.tree.topLevelItemCount())]
        found = None
        for text in text_path:
            found = next((i for i in items if i.text(0).startswith(text)), None)
            if found is None:
                return None
            items = [found.child(k) for k in range(found.childCount())]
        return found

    def _selected(self, item: QTreeWidgetItem | None, _previous=None) -> None:
        self._close_test_panel()
        info = item.data(0, ROLE) if item is not None else None
        if not isinstance(info, dict):
            self.pane.setCurrentWidget(self.details)
            return
        kind = info["kind"]
        if kind == "device":
            info_obj = next((d for d in self.devices if d.name == info["name"]), None)
            lines = info_obj.summary_lines() if info_obj else []
            self.details.setHtml("<pre>" + "\n".join(lines + list(getattr(info_obj, "notes", ()))) + "</pre>")
        elif kind == "note":
            self.details.setHtml(f"<p>{self.driver_note}</p>")
        elif kind == "system":
            s = info["system"]
            rows = "".join(f"<li>slot {k}: {m.model} — {m.description}</li>" for k, m in sorted(s.modules.items()))
            self.details.setHtml(f"<h3>{s.name}</h3><p>Compact FieldPoint over Modbus/TCP</p><ul>{rows}</ul>")
        elif kind == "module":
            m = info["module"]
            ranges = ", ".join(r.name for r in m.ranges)
            self.details.setHtml(f"<h3>{m.model} @ slot {info['slot']}</h3><p>{m.description}</p>"
                                 f"<p>{m.channels} channels; ranges: {ranges}</p>")
        elif kind == "channel":
            panel = ChannelTestPanel(info["system"], info["point"], info["module"], self)
            panel.addRequested.connect(lambda item=item: self.add_to_vi(item))
            self.pane.addWidget(panel)
            self.pane.setCurrentWidget(panel)
            self.test_panel = panel
            panel.start()
            return
        self.pane.setCurrentWidget(self.details)

    def _close_test_panel(self) -> None:
        if self.test_panel is not None:
            self.test_panel.stop()
            self.pane.removeWidget(self.test_panel)
            self.test_panel.deleteLater()
            self.test_panel = None

    # -- Add to VI -------------------------------------------------------------------------------
    def add_to_vi(self, item: QTreeWidgetItem) -> Placed | None:
        info = item.data(0, ROLE)
        if self.vi is None:
            self._say_error("no VI is open to add the I/O point to; open or create a VI first")
            return None
        placed = add_fieldpoint_block(self.vi, info["host"], info["port"], info["point"], is_input=info["input"],
                                      unit=info["unit"])
        self.last_placed = placed
        self.status.setText(f"added {info['point']} to {self.vi.name}: block {placed.block.id}, "
                            f"panel {placed.terminal.type.lower()} {placed.terminal.name!r}")
        self.status.setStyleSheet("")
        self.pointAdded.emit(placed)
        return placed

    def _say_error(self, message: str) -> None:
        self.status.setText(message)
        self.status.setStyleSheet("color: #b00000;")

    def closeEvent(self, event) -> None:
        self._close_test_panel()
        for system in self.systems:
            system.client.close()
        super().closeEvent(event)
