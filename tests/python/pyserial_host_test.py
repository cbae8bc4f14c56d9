#!/usr/bin/env python3
"""A host written with real pyserial (Debian python3-serial) exchanges packets with `hilbench serve`,
over the pty and over --tcp (pyserial's socket:// URL). Exit 77 = skipped (no pyserial)."""
import math
import os
import struct
import subprocess
import sys
import tempfile

try:
    import serial
except ImportError:
    print("SKIP: pyserial is not installed for", sys.executable)
    sys.exit(77)

HILBENCH = sys.argv[1]
PACKET = struct.Struct("<IfffII")  # time, output, control, potentiometer, control_time, dt


def start(args):
    proc = subprocess.Popen([HILBENCH, "serve", "--boot-ms", "50", "--no-realtime"] + args,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ready = proc.stdout.readline()
    assert ready.startswith("ready "), (ready, proc.stderr.read())
    return proc, ready.split()[1]


def exchange(port):
    banner = port.readline()
    assert banner == b"--- MCU starting ---\r\n", banner
    boot = PACKET.unpack(port.read(24))
    assert boot[2] == 0.0 and boot[5] == 0, boot
    previous = boot[0]
    for k in range(100):
        u = 10.0 + k % 50
        port.write(struct.pack("<f", u))
        data = port.read(24)
        assert len(data) == 24, "short packet: %d bytes" % len(data)
        time_us, output, control, pot, control_time, dt = PACKET.unpack(data)
        assert control == u, (control, u)
        assert dt == (time_us - previous) % 2**32, (dt, time_us, previous)
        assert time_us % 4 == 0 and control_time > time_us
        assert math.isclose(pot, 50.0)
        previous = time_us
    port.write(struct.pack("<f", float("nan")))
    assert math.isnan(PACKET.unpack(port.read(24))[2])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        link = os.path.join(tmp, "aeroshield.tty")
        proc, path = start(["--link", link])
        try:
            with serial.Serial(path, 250000, timeout=5) as port:
                exchange(port)
        finally:
            proc.terminate()
            out, err = proc.communicate(timeout=20)
        assert proc.returncode == 0, err
        assert not os.path.lexists(link), "symlink removed at exit"

        proc, url = start(["--tcp", "127.0.0.1:0"])
        try:
            with serial.serial_for_url(url, timeout=5) as port:
                exchange(port)
        finally:
            proc.terminate()
            proc.communicate(timeout=20)
    print("pyserial host: pty and socket:// exchanges OK")


if __name__ == "__main__":
    main()
