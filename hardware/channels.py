"""Physical channel names as NI-DAQmx writes them, expanded and checked against a device.

`myDAQ1/ai0`, `myDAQ1/ai0:1` (a range), `myDAQ1/port0/line0:7`, `myDAQ1/port0` (every line of the
port) and comma-separated lists of these. Expansion gives one physical name per channel or line.
"""
from __future__ import annotations

import re

from labpanel.hardware.device import ChannelKind, DeviceInfo
from labpanel.hardware.errors import ConfigurationError

_ANALOG = re.compile(r"^(?P<prefix>ai|ao)(?P<first>\d+)(?::(?P<last>\d+))?$", re.IGNORECASE)
_LINES = re.compile(r"^port(?P<port>\d+)(?:/line(?P<first>\d+)(?::(?P<last>\d+))?)?$", re.IGNORECASE)


def split_device(name: str) -> tuple[str, str]:
    """`"myDAQ1/ai0:1"` -> `("myDAQ1", "ai0:1")`; refuses a name without a device part."""
    text = name.strip()
    if "/" not in text or text.startswith("/"):
        raise ConfigurationError(
            f"channel {name!r} names no device; write it as DEVICE/CHANNEL, e.g. 'myDAQ1/ai0'"
        )
    device, rest = text.split("/", 1)
    return device, rest


def device_of(names: str) -> str:
    """The one device a comma-separated channel list refers to."""
    devices = {split_device(part)[0] for part in _parts(names)}
    if len(devices) != 1:
        raise ConfigurationError(
            f"channels {names!r} span devices {sorted(devices)}; a task uses one device, make one task per device"
        )
    return devices.pop()


def _parts(names: str) -> list[str]:
    parts = [p.strip() for p in names.split(",") if p.strip()]
    if not parts:
        raise ConfigurationError("no channel given; name one, e.g. 'myDAQ1/ai0'")
    return parts


def _span(first: str, last: str | None, text: str) -> range:
    low, high = int(first), int(last) if last is not None else int(first)
    if high < low:
        raise ConfigurationError(f"channel range {text!r} runs backwards; write the lower number first")
    return range(low, high + 1)


def expand(names: str, kind: ChannelKind, device: DeviceInfo) -> list[str]:
    """Expand a channel list into physical names of `device`, refusing any it does not have."""
    analog = kind in (ChannelKind.AI, ChannelKind.AO)
    valid = device.ai_channels if kind is ChannelKind.AI else device.ao_channels if kind is ChannelKind.AO else device.dio_lines
    if not valid:
        raise ConfigurationError(f"{device.name} ({device.product_type}) has no {kind.value} channels")
    lookup = {v.casefold(): v for v in valid}
    expanded: list[str] = []
    for part in _parts(names):
        dev_name, local = split_device(part)
        if dev_name.casefold() != device.name.casefold():
            raise ConfigurationError(f"channel {part!r} is not on {device.name}; use {device.name}/...")
        wanted_prefix = "ai" if kind is ChannelKind.AI else "ao"
        match = _ANALOG.match(local) if analog else _LINES.match(local)
        if analog and match and match["prefix"].lower() != wanted_prefix:
            match = None
        if not match:
            raise ConfigurationError(f"{part!r} is not a {kind.value} channel of {device.name}; {_choices(kind, valid)}")
        if analog:
            candidates = [f"{device.name}/{wanted_prefix}{i}" for i in _span(match["first"], match["last"], part)]
        elif match["first"] is None:
            port_prefix = f"{device.name}/port{match['port']}/".casefold()
            candidates = [v for v in valid if v.casefold().startswith(port_prefix)]
            if not candidates:
                raise ConfigurationError(f"{part!r}: {device.name} has no port{match['port']}; {_choices(kind, valid)}")
        else:
            lines = _span(match["first"], match["last"], part)
            candidates = [f"{device.name}/port{match['port']}/line{i}" for i in lines]
        for candidate in candidates:
            if candidate.casefold() not in lookup:
                raise ConfigurationError(f"{device.name} has no channel {candidate.split('/', 1)[1]!r} (asked for {part!r}); {_choices(kind, valid)}")
            expanded.append(lookup[candidate.casefold()])
    duplicates = sorted({c for c in expanded if expanded.count(c) > 1})
    if duplicates:
        raise ConfigurationError(f"channel(s) {', '.join(duplicates)} listed twice; name each channel once")
    return expanded


def _choices(kind: ChannelKind, valid: tuple[str, ...]) -> str:
    if kind in (ChannelKind.AI, ChannelKind.AO):
        return "valid channels: " + ", ".join(valid)
    return f"valid lines: {valid[0]} .. {valid[-1]} (e.g. {valid[0].rsplit('/', 1)[0]}/line0:{len(valid) - 1})"


def line_index(physical: str) -> int:
    """`"myDAQ1/port0/line5"` -> 5."""
    return int(physical.rsplit("line", 1)[1])


def channel_index(physical: str) -> int:
    """`"myDAQ1/ai1"` -> 1."""
    return int(re.search(r"(\d+)$", physical).group(1))
