"""The wire layout, read from hilbench's fixtures/protocols/aeroshield.json when it can be found.

The layout is data in hilbench (the server's codec is built from the same JSON), so reading it here keeps
the client and the emulator from drifting apart. A copy of the package used far from the repository falls
back to the layout documented for the real device, or takes a path (argument or HILBENCH_PROTOCOL).
"""
import json
import os
import struct
from collections import namedtuple
from pathlib import Path

from .errors import LayoutError

# The documented AeroShield protocol (docs/reference/aeroshield-mcu.md section 1), used only when no JSON is found.
DOCUMENTED = {
    "name": "aeroshield",
    "banner": "--- MCU starting ---\r\n",
    "baud": 250000,
    "command": {"endianness": "little", "size": 4, "fields": [{"name": "control", "type": "f32"}]},
    "telemetry": {
        "endianness": "little",
        "size": 24,
        "fields": [
            {"name": "time", "type": "u32"},
            {"name": "output", "type": "f32"},
            {"name": "control", "type": "f32"},
            {"name": "potentiometer", "type": "f32"},
            {"name": "control_time", "type": "u32"},
            {"name": "dt", "type": "u32"},
        ],
    },
}

_TYPES = {"u8": "B", "i8": "b", "u16": "H", "i16": "h", "u32": "I", "i32": "i", "f32": "f", "f64": "d"}
_ENDIAN = {"little": "<", "big": ">"}
_REPO_JSON = Path(__file__).resolve().parents[3] / "fixtures" / "protocols" / "aeroshield.json"


class Frame:
    """One direction's layout: a struct.Struct plus the field names in wire order."""

    def __init__(self, spec, where):
        try:
            fields = spec["fields"]
            endian = _ENDIAN[spec.get("endianness", "little")]
            codes = "".join(_TYPES[f["type"]] for f in fields)
            self.names = tuple(f["name"] for f in fields)
        except KeyError as missing:
            raise LayoutError(f"{where}: missing or unknown {missing}") from None
        if len(set(self.names)) != len(self.names):
            raise LayoutError(f"{where}: duplicate field name in {self.names}")
        self.struct = struct.Struct(endian + codes)
        if "size" in spec and spec["size"] != self.struct.size:
            raise LayoutError(f"{where}: fields add up to {self.struct.size} bytes, size says {spec['size']}")
        self.size = self.struct.size
        self.codes = codes


class Layout:
    """Command and telemetry frames, the banner line and the nominal baud of one device protocol."""

    def __init__(self, spec, source):
        self.source = source
        self.name = spec.get("name", "device")
        self.banner = spec.get("banner", "").encode("latin-1")
        self.baud = int(spec.get("baud", 250000))
        self.command = Frame(spec.get("command", {}), f"{source}: command")
        self.telemetry = Frame(spec.get("telemetry", {}), f"{source}: telemetry")
        if self.command.names != ("control",) or self.command.codes != "f":
            raise LayoutError(f"{source}: this client sends one f32 'control' command, "
                              f"the layout has {self.command.names}")
        for needed in ("output", "control"):
            if needed not in self.telemetry.names:
                raise LayoutError(f"{source}: telemetry has no '{needed}' field (has {self.telemetry.names})")
        if self.telemetry.codes[self.telemetry.names.index("control")] != "f":
            raise LayoutError(f"{source}: telemetry 'control' must be f32 to echo the command")
        self.packet_type = namedtuple("Packet", self.telemetry.names)
        # Byte offset of the echoed command, so the echo can be compared bit for bit.
        idx = self.telemetry.names.index("control")
        self.echo_offset = struct.calcsize(self.telemetry.struct.format[:1] + self.telemetry.codes[:idx])

    def decode(self, data):
        return self.packet_type(*self.telemetry.struct.unpack(data))

    def encode(self, u):
        return self.command.struct.pack(u)


def load(path=None):
    """The layout from `path`, else $HILBENCH_PROTOCOL, else the repository's JSON, else the documented one."""
    candidate = path or os.environ.get("HILBENCH_PROTOCOL")
    if candidate:
        try:
            with open(candidate, encoding="utf-8") as f:
                return Layout(json.load(f), str(candidate))
        except OSError as e:
            raise LayoutError(f"cannot read protocol layout {candidate}: {e.strerror}") from None
        except json.JSONDecodeError as e:
            raise LayoutError(f"{candidate}: not valid JSON: {e}") from None
    if _REPO_JSON.is_file():
        with open(_REPO_JSON, encoding="utf-8") as f:
            return Layout(json.load(f), str(_REPO_JSON))
    return Layout(DOCUMENTED, "documented AeroShield layout (built in)")
