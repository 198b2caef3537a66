"""The Compare window: the speed-control VIs run side by side (Operate > Compare..., or the launcher).

Each checked VI (by default the manual's PID, fuzzy and fuzzy-PID speed controls; from a VI
window, that VI as it is now, tuned gains included) runs on a worker thread; the trace that
follows each one's Setpoint is overlaid on one chart, and their step-response metrics stand
side by side in a table (`engines.analysis.metrics_table`).
"""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
from PySide6.QtCore import QThread, Qt, Signal
from PySide6.QtWidgets import (QFileDialog, QHBoxLayout, QHeaderView, QLabel, QListWidget, QListWidgetItem,
                               QMainWindow, QProgressBar, QPushButton, QSplitter, QTableWidget, QTableWidgetItem,
                               QVBoxLayout, QWidget)

from engines.diagram import VI, VIFormatError, load
from engines.examples import FOLDER
from widgets.charts import WaveformChart

SPEED_CONTROL = ("dc_motor_pid", "dc_motor_fuzzy", "dc_motor_fuzzy_pid")
ROLE_VI = Qt.ItemDataRole.UserRole


class CompareThread(QThread):
    """Runs each (name, VI) to its final time; emits the runs, or why they cannot be compared."""

    progress = Signal(int, str)  # runs done, the one starting
    done = Signal(object, object, str)  # runs, metrics {name: StepMetrics}, error ("" when fine)

    def __init__(self, named: list[tuple[str, VI]], parent=None):
        super().__init__(parent)
        self.named = named

    def run(self) -> None:
        from app.commands.compare import Run
        from engines.analysis.vi_metrics import result_metrics, tracking_traces
        from engines.sim.run import Simulation, SimulationError

        runs, metrics = [], {}
        try:
            for k, (name, vi) in enumerate(self.named):
                self.progress.emit(k, name)
                result = Simulation(vi).run()
                traces = tracking_traces(result)
                if not traces:
                    raise ValueError(f"{name} has no chart with a trace named 'Setpoint', so nothing to compare")
                runs.append(Run(name, result, traces[0]))
                metrics[name] = result_metrics(result)[traces[0]]
        except (SimulationError, ValueError) as exc:
            self.done.emit(runs, metrics, str(exc))
            return
        except Exception as exc:  # an engine fault: said in the window, never a traceback
            self.done.emit(runs, metrics, f"internal error ({type(exc).__name__}: {exc})")
            return
        self.progress.emit(len(self.named), "")
        self.done.emit(runs, metrics, "")


class CompareWindow(QMainWindow):
    compared = Signal()

    def __init__(self, current: VI | None = None, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle("Compare speed controllers")
        self.setObjectName("Compare")
        self.thread: CompareThread | None = None
        self.runs: list = []
        self.metrics: dict = {}
        self.vis = QListWidget()
        self.vis.setObjectName("compared VIs")
        self.vis.setToolTip("Check the VIs to run side by side; Add VI... adds any VI with a Setpoint trace.")
        if current is not None:
            self.add_vi(f"{current.name} (this VI)", copy.deepcopy(current), current.path)
        for name in SPEED_CONTROL:
            path = FOLDER / f"{name}.lpvi"
            if path.exists() and (current is None or current.path is None or current.path.resolve() != path):
                self.add_vi(name, None, path)
        self.run_button = QPushButton("Run and compare")
        self.run_button.setObjectName("Run and compare")
        self.run_button.setToolTip("Run every checked VI to its final time and compare their responses")
        self.run_button.clicked.connect(lambda _=False: self.compare())
        add_button = QPushButton("Add VI...")
        add_button.setObjectName("Add VI...")
        add_button.setToolTip("Add a VI file to the comparison")
        add_button.clicked.connect(lambda _=False: self.add_dialog())
        self.progress = QProgressBar()
        self.progress.setObjectName("compare progress")
        self.progress.setToolTip("Runs finished")
        self.progress.setVisible(False)
        self.message = QLabel("")
        self.message.setObjectName("compare message")
        self.message.setWordWrap(True)
        side = QVBoxLayout()
        side.addWidget(QLabel("VIs"))
        side.addWidget(self.vis, 1)
        side.addWidget(add_button)
        side.addWidget(self.run_button)
        side.addWidget(self.progress)
        side.addWidget(self.message)
        side_widget = QWidget()
        side_widget.setLayout(side)
        self.chart = WaveformChart(label="Compared responses", traces=["Setpoint"], history_length=200000,
                                   autoscale_x=True, autoscale_y=True, y_label="response")
        self.chart.setToolTip("The trace that follows each VI's Setpoint, overlaid")
        self.table = QTableWidget(0, 1)
        self.table.setObjectName("compare metrics")
        self.table.setToolTip("Step-response metrics of each run, side by side")
        self.table.verticalHeader().hide()
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        right = QSplitter(Qt.Orientation.Vertical)
        right.addWidget(self.chart)
        right.addWidget(self.table)
        right.setSizes([380, 420])
        body = QSplitter(Qt.Orientation.Horizontal)
        body.addWidget(side_widget)
        body.addWidget(right)
        body.setSizes([240, 860])
        self.setCentralWidget(body)
        self.statusBar()
        self.resize(1150, 820)

    # -- the list -------------------------------------------------------------------------------
    def add_vi(self, name: str, vi: VI | None, path: Path | None) -> QListWidgetItem:
        item = QListWidgetItem(name)
        item.setFlags(item.flags() | Qt.ItemFlag.ItemIsUserCheckable)
        item.setCheckState(Qt.CheckState.Checked)
        item.setData(ROLE_VI, (vi, str(path) if path else ""))
        item.setToolTip(str(path) if path else name)
        self.vis.addItem(item)
        return item

    def add_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Add VI", str(Path.home()), "LabPanel VI (*.lpvi)")
        if path:
            self.add_vi(Path(path).stem, None, Path(path))

    def checked(self) -> list[tuple[str, VI]]:
        named = []
        for k in range(self.vis.count()):
            item = self.vis.item(k)
            if item.checkState() != Qt.CheckState.Checked:
                continue
            vi, path = item.data(ROLE_VI)
            if vi is None:
                vi = load(path)
            named.append((item.text(), vi))
        return named

    # -- comparing --------------------------------------------------------------------------------
    def compare(self) -> bool:
        if self.thread is not None:
            return False
        try:
            named = self.checked()
        except VIFormatError as exc:
            self.message.setText(str(exc))
            return False
        if not named:
            self.message.setText("Check at least one VI to run.")
            return False
        self.thread = CompareThread(named, self)
        self.thread.progress.connect(self._progress)
        self.thread.done.connect(self._done)
        self.progress.setRange(0, len(named))
        self.progress.setValue(0)
        self.progress.setVisible(True)
        self.run_button.setEnabled(False)
        self.message.setText("")
        self.thread.start()
        return True

    def _progress(self, done: int, name: str) -> None:
        self.progress.setValue(done)
        self.statusBar().showMessage(f"Running {name}..." if name else "Done.")

    def _done(self, runs: list, metrics: dict, error: str) -> None:
        from app.commands.compare import common_grid
        from app.errors import UserError
        from engines.analysis import metrics_table

        thread, self.thread = self.thread, None
        if thread is not None:
            thread.wait()
        self.run_button.setEnabled(True)
        self.progress.setVisible(False)
        if error:
            self.message.setText(f"Could not compare: {error}")
            return
        self.runs, self.metrics = runs, metrics
        try:
            rows = metrics_table(metrics)
            t, columns = common_grid(runs)
        except (ValueError, UserError) as exc:
            self.message.setText(f"Could not compare: {exc}")
            return
        self.table.setColumnCount(len(rows[0]))
        self.table.setHorizontalHeaderLabels(rows[0])
        self.table.setRowCount(len(rows) - 1)
        for r, row in enumerate(rows[1:]):
            for c, text in enumerate(row):
                item = QTableWidgetItem(text)
                if c:
                    item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
                self.table.setItem(r, c, item)
        setpoint = np.interp(t, runs[0].result.t, runs[0].result.signals["Setpoint"])
        unit = runs[0].result.units.get(runs[0].trace, "")
        self.chart.apply_config({"traces": list(columns) + ["Setpoint"], "units": unit})
        self.chart.set_data(t, np.column_stack(list(columns.values()) + [setpoint]))
        self.chart.refresh()
        self.statusBar().showMessage(f"Compared {len(runs)} runs.")
        self.compared.emit()

    def table_rows(self) -> list[list[str]]:
        header = [self.table.horizontalHeaderItem(c).text() for c in range(self.table.columnCount())]
        return [header] + [[self.table.item(r, c).text() for c in range(self.table.columnCount())]
                           for r in range(self.table.rowCount())]

    def closeEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if self.thread is not None:
            self.thread.wait(10000)
        event.accept()
