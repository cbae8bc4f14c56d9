"""Host client for hilbench's emulated AeroShield (and the real device): pyserial + struct."""
from .errors import (EchoMismatchError, HostError, LayoutError, NoBannerError, PortError, ReplyTimeoutError,
                     ShortPacketError)
from .host import AeroShieldHost
from .layout import Layout, load as load_layout
from .record import PacketRecord, read_record

__all__ = ["AeroShieldHost", "Layout", "load_layout", "HostError", "PortError", "NoBannerError",
           "ShortPacketError", "ReplyTimeoutError", "EchoMismatchError", "LayoutError", "PacketRecord", "read_record"]
