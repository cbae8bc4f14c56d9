"""AeroShieldHost: the host side of the AeroShield serial protocol, over anything pyserial can open.

Like a lab script: open the port (the Uno resets on open), wait for the banner line, read the one
unsolicited packet, then one 24-byte packet per 4-byte command. There is no framing on the wire, so the
client checks every echo: a lost or extra byte shows up there first.
"""
import os
import time

try:
    import serial
except ImportError as e:  # pragma: no cover - depends on the interpreter
    raise ImportError(
        "hilbench_client needs pyserial: on Debian `apt install python3-serial` and run /usr/bin/python3"
    ) from e

from . import layout as layout_module
from .errors import EchoMismatchError, NoBannerError, PortError, ReplyTimeoutError, ShortPacketError


def _show(data, limit=32):
    shown = repr(bytes(data[:limit]))
    return shown + ("..." if len(data) > limit else "")


class AeroShieldHost:
    """One connection to an AeroShield (real or `hilbench serve`).

    host = AeroShieldHost(); boot = host.open("./aeroshield.tty"); p = host.step(25.0); host.close()
    or as a context manager: with AeroShieldHost() as host: host.open(url) ...
    """

    def __init__(self, layout=None, timeout=0.5, banner_timeout=5.0, check_echo=True):
        """layout: a path to a protocol JSON (default: hilbench's, else the documented layout).
        timeout: seconds to wait for each reply packet. banner_timeout: seconds from open to the banner
        (the device boots for about 2 s). check_echo: raise EchoMismatchError when a packet's control field
        is not, bit for bit, the command just sent."""
        self.layout = layout if isinstance(layout, layout_module.Layout) else layout_module.load(layout)
        self.timeout = float(timeout)
        self.banner_timeout = float(banner_timeout)
        self.check_echo = check_echo
        self.port = None
        self.url = None
        self.packets = 0  # packets received since open, the boot packet included
        self.last_raw = b""
        self.last_sent = b""

    # -- connection -------------------------------------------------------------------------------
    def open(self, url, baud=None, reset=True):
        """Open `url` (a device path, a pty link, socket://host:port, anything serial_for_url accepts) and
        return the boot packet. reset=False: the device does not reset on open (`--no-reset-on-open`,
        `--attach`): no banner is awaited and None is returned."""
        self.close()
        baud = baud or self.layout.baud
        try:
            self.port = serial.serial_for_url(url, baudrate=baud, timeout=self.timeout)
        except (serial.SerialException, ValueError, OSError) as e:
            raise PortError(f"cannot open {url}: {self._reason(e)} (is `hilbench serve` running? "
                            f"its ready line names the link)") from None
        self.url = url
        self.packets = 0
        if not reset:
            return None
        rest = self._wait_banner(baud)
        return self._read_packet(rest, "the boot packet after the banner")

    def close(self):
        if self.port is not None:
            try:
                self.port.close()
            finally:
                self.port = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- exchange ---------------------------------------------------------------------------------
    def step(self, u):
        """Send one command (percent, sent as one little-endian f32) and return the decoded reply."""
        if self.port is None:
            raise PortError("step() before open(): no port")
        sent = self.layout.encode(u)
        self.port.write(sent)
        self.last_sent = sent
        packet = self._read_packet(b"", f"the reply to command {u:g} %")
        if self.check_echo:
            at = self.layout.echo_offset
            echo = self.last_raw[at:at + len(sent)]
            if echo != sent:
                raise EchoMismatchError(
                    f"echo mismatch on packet {self.packets}: sent {sent.hex(' ')}, device echoed "
                    f"{echo.hex(' ')}: a byte was lost or added on the wire and the framing has shifted "
                    f"(reopen the port to reset the device)")
        return packet

    # -- internals --------------------------------------------------------------------------------
    def _wait_banner(self, baud):
        """Read until the banner line; bytes before it (boot noise) are skipped. Returns what followed."""
        banner = self.layout.banner
        deadline = time.monotonic() + self.banner_timeout
        data = bytearray()
        # Short reads while waiting (a silent port is noticed within 0.1 s of the deadline); the packet
        # timeout is put back on every way out, since _read_packet relies on it.
        self.port.timeout = 0.1
        try:
            while True:
                at = data.find(banner)
                if at >= 0:
                    return bytes(data[at + len(banner):])
                if deadline - time.monotonic() <= 0:
                    break
                data += self.port.read(max(1, self.port.in_waiting))
        finally:
            self.port.timeout = self.timeout
        where = f"no banner within {self.banner_timeout:g} s on {self.url}"
        if not data:
            raise NoBannerError(f"{where}: nothing received (is the device powered and the baud right? "
                                f"host at {baud} baud)")
        raise NoBannerError(f"{where} (is the baud right? host at {baud} baud): received {len(data)} bytes "
                            f"that do not contain {banner!r}: {_show(data)}")

    def _read_packet(self, head, what):
        size = self.layout.telemetry.size
        data = bytearray(head)
        if len(data) < size:
            # One read: pyserial itself waits up to port.timeout (self.timeout, set at open and restored
            # after the banner) for all the bytes. Do not set port.timeout per packet: pyserial's setter
            # reconfigures the port (tcgetattr + tcsetattr) each time, which doubled the cost of a step.
            data += self.port.read(size - len(data))
        if not data:
            raise ReplyTimeoutError(
                f"timeout: no reply within {self.timeout:g} s on {self.url} (0 of {size} bytes) waiting for "
                f"{what}: did the command reach the device?")
        if len(data) < size:
            raise ShortPacketError(
                f"short packet: {len(data)} of {size} bytes within {self.timeout:g} s on {self.url} waiting "
                f"for {what}: bytes were lost on the wire, so later packets are misaligned")
        self.last_raw = bytes(data[:size])
        self.packets += 1
        return self.layout.decode(self.last_raw)

    @staticmethod
    def _reason(e):
        # pyserial's message repeats the path twice; the errno's own text is the useful part.
        code = getattr(e, "errno", None)
        if isinstance(code, int):
            return os.strerror(code)
        return str(e)
