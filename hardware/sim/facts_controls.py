"""The FACTS benches' controller: the interface board, the FPGA kit (rig 1) and the DSP kit (rig 2).

The kit holds the converters' references (source magnitude, STATCOM magnitude and angle, SSSC
angle); the interface board's push buttons and the kit's own keys step them (spec G14). Keys are
pressed and released at bench times: a press acts once at once, a key still held after 0.5 s
repeats at 10 presses/s. Nothing here is thread-safe on its own: the bench (facts_bench.py) calls
it under its lock.

Step sizes. G14 sets 0.5 % per magnitude press; at 300 V that moves the source by 0.61 V, so the
sending-end meter jumps 109.6 -> 110.2 V and step 4's "110 V" cannot be set. A press here is
0.1 % (0.12 V at the source), and a magnitude key held for 2 s repeats in 1 % steps, so 0 -> 90 %
still takes about 10 s of holding. Angles: 1 degree per press, as G14.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from labpanel.hardware.errors import ConfigurationError

MAGNITUDE_STEP = 0.001  # 0.1 % of full modulation per press
MAGNITUDE_FAST_STEP = 0.01  # per repeat once a magnitude key has been held FAST_AFTER_S
ANGLE_STEP_DEG = 1.0
REPEAT_DELAY_S = 0.5
REPEAT_RATE_HZ = 10.0
FAST_AFTER_S = 2.0
SSSC_RESET_ANGLE_DEG = 90.0  # G16: quadrature-leading after RESET

FPGA_MODES = ("NONE", "STATCOM", "SSSC", "UPFC")


@dataclass
class References:
    """What the controller drives the converters with (the PWM references)."""

    m_src: float = 0.0
    m_st: float = 0.0
    delta_st_deg: float = 0.0
    theta_se_deg: float = SSSC_RESET_ANGLE_DEG

    def reset(self) -> None:
        self.m_src, self.m_st, self.delta_st_deg, self.theta_se_deg = 0.0, 0.0, 0.0, SSSC_RESET_ANGLE_DEG


def step_magnitude(value: float, sign: int, repeat_index: int) -> float:
    """`value` moved one press (or one repeat) up or down, kept inside 0-100 % on the 0.1 % grid."""
    held_s = REPEAT_DELAY_S + repeat_index / REPEAT_RATE_HZ if repeat_index > 0 else 0.0
    step = MAGNITUDE_FAST_STEP if held_s >= FAST_AFTER_S else MAGNITUDE_STEP
    return min(1.0, max(0.0, round((value + sign * step) / MAGNITUDE_STEP) * MAGNITUDE_STEP))


def step_angle(value: float, sign: int) -> float:
    """One degree up or down, wrapping inside -180...+180 (as the kit's display counts)."""
    new = value + sign * ANGLE_STEP_DEG
    if new > 180.0:
        new -= 360.0
    elif new <= -180.0:
        new += 360.0
    return float(round(new))


class KeyTimer:
    """Which keys are held since when, and how many repeats each has already made."""

    def __init__(self) -> None:
        self._held: dict[str, tuple[float, int]] = {}

    def press(self, key: str, now: float) -> bool:
        """True if this is a new press (a second press of a held key is ignored, as auto-repeat is)."""
        if key in self._held:
            return False
        self._held[key] = (now, 0)
        return True

    def release(self, key: str) -> None:
        self._held.pop(key, None)

    def release_all(self) -> None:
        self._held.clear()

    def held(self) -> list[str]:
        return list(self._held)

    def due_repeats(self, now: float) -> list[tuple[str, int]]:
        """(key, repeat index 1, 2, ...) for every repeat that has fallen due by `now`."""
        due = []
        for key, (since, done) in list(self._held.items()):
            elapsed = now - since - REPEAT_DELAY_S
            if elapsed < -1e-9:
                continue
            total = 1 + int(math.floor(elapsed * REPEAT_RATE_HZ + 1e-9))
            due.extend((key, n) for n in range(done + 1, total + 1))
            self._held[key] = (since, total)
        return due


class Controller:
    """The kit of one rig: power, references, keys, display. Subclasses map keys to actions."""

    name = "kit"
    board_keys: tuple[str, ...] = ()
    kit_keys: tuple[str, ...] = ()

    def __init__(self) -> None:
        self.powered = False
        self.references = References()
        self.last_adjusted = ""  # what the display shows beside the mode
        self.select_up = True  # rig 1's select switch; rig 2 ignores it

    # -- power and reset -------------------------------------------------------------------------
    def set_power(self, on: bool) -> None:
        if on and not self.powered:
            self.references.reset()
            self.last_adjusted = ""
            self.on_reset()
        self.powered = bool(on)

    def reset(self) -> None:
        """The kit's RESET key: every reference to its reset value."""
        if not self.powered:
            return
        self.references.reset()
        self.last_adjusted = ""
        self.on_reset()

    def on_reset(self) -> None:
        pass

    # -- keys ------------------------------------------------------------------------------------
    def check_key(self, part: str, key: str) -> None:
        keys = self.board_keys if part == "board" else self.kit_keys
        if key not in keys:
            where = "interface board" if part == "board" else f"{self.name}"
            raise ConfigurationError(f"the {where} has no key {key!r}; its keys are {', '.join(keys)}")

    def act(self, part: str, key: str, repeat_index: int) -> str | None:
        """Apply one press (repeat_index 0) or repeat of `key`; a sentence if it did nothing."""
        if not self.powered:
            return f"{self.name} is off: turn it on first; its keys and the interface board do nothing without it"
        return self.board_action(key, repeat_index) if part == "board" else self.kit_action(key, repeat_index)

    def board_action(self, key: str, repeat_index: int) -> str | None:
        raise NotImplementedError

    def kit_action(self, key: str, repeat_index: int) -> str | None:
        raise NotImplementedError

    # -- what runs --------------------------------------------------------------------------------
    def runs(self, converter: str) -> bool:
        """Does the kit send PWM to `converter` ("source", "statcom", "sssc")?"""
        raise NotImplementedError

    def display(self) -> str:
        raise NotImplementedError

    def display_caption(self) -> str:
        raise NotImplementedError

    # -- shared adjustments -------------------------------------------------------------------------
    def _magnitude(self, which: str, sign: int, repeat_index: int) -> None:
        refs = self.references
        setattr(refs, which, step_magnitude(getattr(refs, which), sign, repeat_index))
        self.last_adjusted = which

    def _angle(self, which: str, sign: int) -> None:
        refs = self.references
        setattr(refs, which, step_angle(getattr(refs, which), sign))
        self.last_adjusted = which

    def _value_text(self) -> tuple[str, str]:
        """(7-segment label, value) of the reference last adjusted."""
        refs = self.references
        if self.last_adjusted == "m_src":
            return "Src", f"{refs.m_src * 100:5.1f}"
        if self.last_adjusted == "m_st":
            return "St.n", f"{refs.m_st * 100:5.1f}"
        if self.last_adjusted == "delta_st_deg":
            return "St.A", f"{refs.delta_st_deg:5.0f}"
        if self.last_adjusted == "theta_se_deg":
            return "SE.A", f"{refs.theta_se_deg:5.0f}"
        return "", ""

    def _caption_of_value(self) -> str:
        refs = self.references
        return {"m_src": f"source modulation index {refs.m_src * 100:.1f} %",
                "m_st": f"STATCOM modulation index {refs.m_st * 100:.1f} %",
                "delta_st_deg": f"STATCOM angle {refs.delta_st_deg:+.0f}°",
                "theta_se_deg": f"SSSC angle {refs.theta_se_deg:+.0f}°"}.get(self.last_adjusted, "")


class FpgaKit(Controller):
    """Rig 1: the FPGA kit with its mode selector, SW5/SW6 (STATCOM angle) and RESET.

    Interface board: SW1 up / SW2 down step the source magnitude with the select switch up and the
    STATCOM magnitude with it down; SW3 up / SW4 down step the SSSC angle (G14).
    """

    name = "the FPGA kit"
    board_keys = ("SW1", "SW2", "SW3", "SW4")
    kit_keys = ("SW5", "SW6")

    def __init__(self) -> None:
        super().__init__()
        self.mode = "NONE"

    def set_mode(self, mode: str) -> None:
        mode = str(mode).strip().upper()
        if mode not in FPGA_MODES:
            raise ConfigurationError(f"the FPGA kit has no mode {mode!r}; choose one of {', '.join(FPGA_MODES)}")
        self.mode = mode

    def board_action(self, key: str, repeat_index: int) -> str | None:
        if key in ("SW1", "SW2"):
            self._magnitude("m_src" if self.select_up else "m_st", +1 if key == "SW1" else -1, repeat_index)
        else:
            self._angle("theta_se_deg", +1 if key == "SW3" else -1)
        return None

    def kit_action(self, key: str, repeat_index: int) -> str | None:
        self._angle("delta_st_deg", +1 if key == "SW5" else -1)
        return None

    def runs(self, converter: str) -> bool:
        if not self.powered:
            return False
        if converter == "source":
            return True
        return self.mode == "UPFC" or self.mode == converter.upper()

    def display(self) -> str:
        if not self.powered:
            return ""
        label, value = self._value_text()
        mode = {"NONE": "nonE", "STATCOM": "StAt", "SSSC": "SSSC", "UPFC": "UPFC"}[self.mode]
        return f"{mode} {label} {value}".rstrip() if label else mode

    def display_caption(self) -> str:
        if not self.powered:
            return "FPGA kit off"
        value = self._caption_of_value()
        what = "No operation selected (source only)" if self.mode == "NONE" else f"{self.mode} operation"
        return what + (f"; {value}" if value else "")


class DspKit(Controller):
    """Rig 2: the DSP kit. After power-on or RESET its display shows the mode menu and SW2 selects
    STATCOM operation (step 12); in STATCOM mode SW2 raises and SW3 lowers the angle (step 17).

    Interface board: SW1 up / SW2 down the source magnitude, SW3 up / SW4 down the STATCOM's (G14).
    """

    name = "the DSP kit"
    board_keys = ("SW1", "SW2", "SW3", "SW4")
    kit_keys = ("SW1", "SW2", "SW3", "SW4")

    def __init__(self) -> None:
        super().__init__()
        self.statcom_selected = False
        self._selecting_press = False  # the press that chose STATCOM does not go on to move the angle

    def on_reset(self) -> None:
        self.statcom_selected = False

    @property
    def mode(self) -> str:
        return "STATCOM" if self.statcom_selected else "MENU"

    def board_action(self, key: str, repeat_index: int) -> str | None:
        which = "m_src" if key in ("SW1", "SW2") else "m_st"
        self._magnitude(which, +1 if key in ("SW1", "SW3") else -1, repeat_index)
        return None

    def kit_action(self, key: str, repeat_index: int) -> str | None:
        if repeat_index == 0:
            self._selecting_press = False
        elif self._selecting_press:
            return None  # SW2 still held from choosing STATCOM in the menu
        if not self.statcom_selected:
            if key == "SW2":
                self.statcom_selected = self._selecting_press = True
                return None
            return f"{key} has no use in the DSP kit's mode menu: press SW2 to select STATCOM operation"
        if key in ("SW2", "SW3"):
            self._angle("delta_st_deg", +1 if key == "SW2" else -1)
            return None
        return f"{key} has no use in STATCOM operation: SW2 raises and SW3 lowers the STATCOM angle; RESET returns to the menu"

    def runs(self, converter: str) -> bool:
        if not self.powered:
            return False
        return converter == "source" or (converter == "statcom" and self.statcom_selected)

    def display(self) -> str:
        if not self.powered:
            return ""
        if not self.statcom_selected:
            return "SEL 2-StAt"
        label, value = self._value_text()
        return f"StAt {label} {value}".rstrip() if label else "StAt"

    def display_caption(self) -> str:
        if not self.powered:
            return "DSP kit off"
        if not self.statcom_selected:
            return "Mode menu: press SW2 on the kit to select STATCOM operation"
        value = self._caption_of_value()
        return "STATCOM operation" + (f"; {value}" if value else "")
