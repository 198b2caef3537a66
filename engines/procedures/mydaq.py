"""Experiment on NI myDAQ: acquire an analog or digital signal (manual, Procedure 1-11)."""
from __future__ import annotations

from labpanel.engines.procedures.model import Mistake, Procedure, Step, Verdict, not_yet, verdict
from labpanel.engines.procedures.vi_checks import ELECTRICAL, blocks_of, equation_problem, subsystems
from labpanel.engines.procedures.workbench import Workbench

DAQ = "DAQ Assistant"
ON_DEMAND = "1 Sample (On Demand)"


def _step1(w: Workbench) -> Verdict:
    if w.daq.device is None:
        return not_yet("no myDAQ is attached: LabPanel's simulated myDAQ1 is listed in Tools > DAQ Assistant; a "
                       "real one appears when NI-DAQmx sees it")
    return verdict(w.daq.supply_on, "switch on the regulated power supply (the bench instruments' Output button)")


def _wired(terminal: str, source: str):
    def check(w: Workbench) -> Verdict:
        wired = w.daq.wiring.get(terminal)
        if wired is None:
            return Verdict(False, f"LabPanel cannot see the wires of a real myDAQ: connect {source} to {terminal}, "
                           "then press Done", can_confirm=True)
        return verdict(wired == source, f"{terminal} is wired to {wired}; the manual wires {source} there")
    return check


def _daq_blocks(w: Workbench, signal: str = "Analog Input"):
    return [(o.vi, b) for o in w.vis for b in blocks_of(o.vi, DAQ) if b.params.get("signal", "Analog Input") == signal]


def _step4(w: Workbench) -> Verdict:
    return verdict(bool(w.vis), "open a blank VI: File > New VI (Ctrl+N)")


def _step5(w: Workbench) -> Verdict:
    return verdict(bool(_daq_blocks(w)) or w.daq.assistant_open,
                   "right-click the block diagram > Express > Input > DAQ Assistant (or Tools > DAQ Assistant)")


def _step6(w: Workbench) -> Verdict:
    blocks = _daq_blocks(w)
    if not blocks:
        return not_yet("in the DAQ Assistant: Acquire Signals > Analog Input > Voltage > ai0, then Finish")
    return verdict(any(str(b.params.get("channel", "")).endswith("/ai0") for _, b in blocks),
                   "the DAQ Assistant reads another channel; the supply is wired to ai0")


def _step7(w: Workbench) -> Verdict:
    blocks = [(vi, b) for vi, b in _daq_blocks(w) if str(b.params.get("channel", "")).endswith("/ai0")]
    modes = {b.params.get("mode") for _, b in blocks}
    return verdict(ON_DEMAND in modes, f"set the acquisition mode to {ON_DEMAND} (double-click the block)"
                   + (f"; it is {', '.join(sorted(map(str, modes)))}" if modes else ""))


def _with_indicator(w: Workbench):
    found = []
    for vi, block in _daq_blocks(w):
        kinds = {b.id: b.type for b in vi.diagram.blocks}
        if any(x.source.block == block.id and kinds.get(x.target.block) in ("Indicator", "Chart")
               for x in vi.diagram.wires):
            found.append(vi)
    return found


def _step8(w: Workbench) -> Verdict:
    return verdict(bool(_with_indicator(w)), "wire a numeric Indicator to the DAQ Assistant's data terminal "
                   "(right-click the terminal > Create > Indicator)")


def _step9(w: Workbench) -> Verdict:
    names = {vi.name for vi in _with_indicator(w)}
    return verdict(any(r.vi_name in names for r in w.runs), "run the VI (Ctrl+R) and read the supply's voltage")


def _drives_motor(vi) -> bool:
    daq = {b.id for b in blocks_of(vi, DAQ)}
    motor = {b.id for b, sub in subsystems(vi) if not equation_problem(sub, ELECTRICAL)}
    return any(x.source.block in daq and x.target.block in motor for x in vi.diagram.wires)


def _step10(w: Workbench) -> Verdict:
    names = {o.vi.name for o in w.vis if _drives_motor(o.vi)}
    if not names:
        return not_yet("wire the DAQ Assistant's data to the motor's Vapp (the dc_motor_mydaq example is this VI)")
    return verdict(any(r.vi_name in names for r in w.runs), "run it and turn the supply: the motor follows")


def _step11(w: Workbench) -> Verdict:
    blocks = _daq_blocks(w, "Digital Input")
    if not blocks:
        return not_yet("add a DAQ Assistant for Digital Input (port0/line0) the same way")
    names = {vi.name for vi, _ in blocks}
    return verdict(any(r.vi_name in names for r in w.runs), "run the VI with the digital input")


def _supply_beyond_range(w: Workbench) -> str:
    ranges = [float(b.params.get("max_val", 10.0)) for _, b in _daq_blocks(w)]
    if w.daq.supply_on and ranges and w.daq.supply_volts > max(ranges):
        return (f"the supply gives {w.daq.supply_volts:g} V but the input range ends at {max(ranges):g} V: the myDAQ "
                "clips the reading there (and its inputs take at most ±10 V); lower the supply")
    return ""


PROCEDURE = Procedure(
    id="mydaq",
    title="Experiment on NI myDAQ: acquire an analog or digital signal",
    experiment="NI myDAQ",
    state_kind="workbench",
    extra={"aim": 'To acquire Analog/Digital signal by interfacing NI myDAQ with LABVIEW.'},
    source="Experiment on NI myDAQ, Procedure 1-11",
    steps=(
        Step("1", "Connect NI myDAQ to the PC by USB and switch on the RPS.", _step1,
             "The simulated myDAQ1 is always attached; switch the supply on in the bench instruments."),
        Step("2", "Connect the positive terminal of the 0-30 V supply to AI0+.", _wired("AI0+", "RPS+"),
             "The simulated bench is wired as the manual wires it."),
        Step("3", "Connect the negative terminal of the supply to AI0−.", _wired("AI0-", "RPS-")),
        Step("4", "Open a blank VI.", _step4, "File > New VI (Ctrl+N)."),
        Step("5", "Right-click the block diagram: Express > Input > DAQ Assistant.", _step5),
        Step("6", "Acquire Signals > Analog Input > Voltage > ai0 > Finish.", _step6),
        Step("7", "Select the acquisition mode 1 Sample (On Demand), then OK.", _step7),
        Step("8", "Connect a numeric indicator to the DAQ Assistant's data terminal.", _step8),
        Step("9", "Run the VI and observe the result.", _step9),
        Step("10", "Apply the supply through myDAQ as the DC motor model's input voltage and observe.", _step10,
             "Open \"Drive the DC motor model from myDAQ\" in the launcher."),
        Step("11", "Acquire a digital input signal the same way.", _step11,
             "DAQ Assistant > Acquire Signals > Digital Input > Line Input > port0/line0."),
    ),
    mistakes=(Mistake(_supply_beyond_range),),
)
