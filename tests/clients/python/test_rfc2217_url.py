#!/usr/bin/env python3
"""`hilbench serve --rfc2217` with pyserial's own rfc2217:// client (serial.serial_for_url): the host API
unchanged, bit-exact echoes through Telnet's 0xFF doubling, a speed change that garbles as on a pty and
one that --baud auto follows, DTR as the Uno's reset, purges, and the PID example settling unchanged."""
import csv
import os
import random
import struct
import time
import unittest

import serial

import serve_fixture
from serve_fixture import Server, run_example
from hilbench_client import AeroShieldHost
from hilbench_client.errors import HostError

BANNER = b"--- MCU starting ---"
# pyserial's rfc2217 open() takes about 200 ms (it polls each answer every 50 ms) after raising DTR, and
# ends by discarding what it has received; a boot shorter than that would lose the banner to it, as a
# real board behind a network serial server would. The real boot is 2 s; 600 ms keeps these tests short.
BOOT_MS = 600


def read_until(port, needle, timeout_s):
    """Bytes read until `needle` appears or the time is up."""
    data = bytearray()
    deadline = time.monotonic() + timeout_s
    port.timeout = 0.1
    while needle not in data and time.monotonic() < deadline:
        data += port.read(256)
    return bytes(data)


def floats_with_ff_bytes(count, seed):
    """Finite f32 commands, most with a 0xFF byte somewhere (Telnet must double it), some huge."""
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        b = bytearray(rng.randrange(256) for _ in range(4))
        b[rng.randrange(3)] = 0xFF
        b[3] = rng.choice([0x40, 0x41, 0x42, 0xC1, 0x3F, 0x00, 0xFF])  # 0xFF..: -1e38-ish, still finite
        if b[3] == 0xFF:
            b[2] &= 0x7F
        value = struct.unpack("<f", bytes(b))[0]
        if value == value and abs(value) != float("inf"):
            out.append(value)
    return out


class Rfc2217Url(unittest.TestCase):
    def test_banner_boot_packet_and_a_thousand_exact_echoes(self):
        commands = floats_with_ff_bytes(1000, seed=2217)
        with_ff = sum(1 for u in commands if b"\xff" in struct.pack("<f", u))
        self.assertGreater(with_ff, 990)
        with Server(rfc2217=True, boot_ms=BOOT_MS) as server:
            self.assertTrue(server.url.startswith("rfc2217://127.0.0.1:"), server.url)
            with AeroShieldHost() as host:
                boot = host.open(server.url)
                self.assertEqual((boot.control, boot.dt), (0.0, 0))
                for u in commands:
                    p = host.step(u)  # raises on a short packet or an echo that differs
                    self.assertEqual(struct.pack("<f", p.control), struct.pack("<f", u))
                self.assertEqual(host.packets, 1001)
        self.assertEqual(server.stopped["commands"], 1000)
        t = server.stopped["transport"]
        self.assertEqual(t["dtr_resets"], 1)
        self.assertEqual(t["refused_settings"], 0)
        self.assertEqual(t["refused_options"], 1)  # pyserial asks for ECHO, which a serial port has not
        self.assertEqual((t["invalid_iac"], t["malformed_com_port"], t["truncated_at_close"]), (0, 0, 0))
        self.assertEqual(server.stopped["baud_garbled_bytes"], 0)

    def test_a_speed_change_garbles_as_on_a_pty_and_baud_auto_follows_it(self):
        with Server(rfc2217=True, boot_ms=BOOT_MS) as server:
            with AeroShieldHost(timeout=0.3) as host:
                host.open(server.url)
                host.step(5.0)
                host.port.baudrate = 115200  # sent as SET-BAUDRATE; pyserial waits for the answer
                with self.assertRaises(HostError):
                    for _ in range(5):
                        host.step(5.0)
        self.assertGreater(server.stopped["baud_garbled_bytes"], 0)
        self.assertEqual(server.stopped["host_baud_mismatch"], 115200)
        self.assertEqual(server.stopped["transport"]["host_baud"], 115200)  # the last speed the client set

        with Server("--baud", "auto", rfc2217=True, boot_ms=BOOT_MS) as server:
            self.assertIn("auto", server.ready)
            with AeroShieldHost() as host:
                boot = host.open(server.url, baud=115200)
                self.assertEqual(boot.control, 0.0)
                for k in range(20):
                    self.assertEqual(host.step(k * 0.5).control, k * 0.5)
        self.assertEqual(server.stopped["baud"], 115200)
        self.assertEqual(server.stopped["baud_garbled_bytes"], 0)

    def test_dtr_raised_resets_and_a_host_that_keeps_it_low_gets_no_reset(self):
        with Server(rfc2217=True, boot_ms=BOOT_MS) as server:
            port = serial.serial_for_url(server.url, baudrate=250000, timeout=0.1)
            try:
                self.assertIn(BANNER, read_until(port, BANNER, 5.0))
                port.dtr = False
                port.dtr = True  # low -> high: the auto-reset
                self.assertIn(BANNER, read_until(port, BANNER, 5.0))
                port.reset_input_buffer()   # PURGE-DATA, answered (pyserial raises on no answer)
                port.reset_output_buffer()
            finally:
                port.close()
            quiet = serial.serial_for_url(server.url, baudrate=250000, timeout=0.1, do_not_open=True)
            quiet.dtr = False
            quiet.open()
            try:
                self.assertNotIn(BANNER, read_until(quiet, BANNER, 1.0))  # no reset, no banner
                quiet.dtr = True
                self.assertIn(BANNER, read_until(quiet, BANNER, 5.0))
            finally:
                quiet.close()
        t = server.stopped["transport"]
        self.assertEqual(t["connections"], 2)
        self.assertEqual(t["dtr_resets"], 3)
        self.assertEqual(t["purges"], 2 + 2 + 2)  # each open purges both ways, and the explicit two

    def test_lockstep_boots_once_the_clients_open_is_done(self):
        # In lockstep the boot takes no wall time: the banner is written when pyserial's open() has
        # purged both ways (the transport's host_ready), not at DTR, or pyserial's own purge would eat it.
        with Server("--clock", "lockstep", "--ts", "0.02", rfc2217=True) as server:
            for _ in range(3):
                with AeroShieldHost() as host:
                    boot = host.open(server.url)
                    self.assertEqual(boot.dt, 0)
                    self.assertEqual(host.step(20.0).control, 20.0)
        self.assertEqual(server.stopped["transport"]["dtr_resets"], 3)

    def test_pid_example_settles_through_an_rfc2217_url(self):
        with Server(rfc2217=True, boot_ms=BOOT_MS) as server:
            out_prefix = os.path.join(server.dir, "pid")
            result = run_example("pid.py", server.url, "--steps", "30,60", "--step-s", "6", "--out", out_prefix,
                                 "--live-every", "0", cwd=server.dir)
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            self.assertIn("PASS", result.stdout)
            with open(out_prefix + ".csv", newline="") as f:
                rows = list(csv.DictReader(f))
        self.assertGreater(len(rows), 0.8 * 12.0 / 0.02)
        for r in rows:
            self.assertEqual(r["echo_hex"], r["command_hex"], r)


if __name__ == "__main__":
    serve_fixture.main()
