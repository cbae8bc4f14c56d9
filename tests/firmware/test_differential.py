#!/usr/bin/env python3
"""Differential test: the protocol-level emulation (`hilbench serve`) against the device firmware itself
(the AeroShield sketch in simavr, `hilbench firmware`), both in lockstep at ts = 20 ms, fed the same
command bytes after the same boot. Every packet must agree field by field: the echo bit for bit, the
potentiometer exactly, and the angle within one sensor step (270/4096 deg) plus the integration and
timing tolerance (the two benches latch the sensor some hundred microseconds apart inside a cycle); dt is
the host period in both (time fields otherwise aside: the sketch's instruction timing is its own)."""
import struct
import unittest

import firmware_fixture
from firmware_fixture import firmware, serve

from hilbench_client.host import AeroShieldHost

SENSOR_STEP_DEG = 270.0 / 4096.0
TIMING_TOL_DEG = 0.1
# Open loop through the controllable range (the hold command is 14 % at 30 deg, 24 % near 80 deg),
# with raw payloads the firmware must pass through untouched.
COMMANDS = [0.0] * 10 + [12.0] * 60 + [20.0] * 60 + [5.0] * 40 + [16.5] * 50 + [0.0] * 30
ODD_PAYLOADS = [bytes.fromhex("0100c07f"), struct.pack("<f", 150.0), struct.pack("<f", -3.0)]


def run(process):
    with process as p:
        host = AeroShieldHost(timeout=5.0, banner_timeout=30.0)
        packets, raws = [host.open(p.link)], [host.last_raw]
        payloads = [struct.pack("<f", u) for u in COMMANDS[:100]] + ODD_PAYLOADS + \
            [struct.pack("<f", u) for u in COMMANDS[100:]]
        for payload in payloads:
            host.port.write(payload)
            host.last_sent = payload
            packets.append(host._read_packet(b"", "reply to " + payload.hex()))
            raws.append(host.last_raw)
        host.close()
        p.stop()
    return packets, raws, payloads


class Differential(unittest.TestCase):
    def test_serve_and_firmware_agree_packet_by_packet(self):
        # serve handles a lockstep open once pyserial has finished open() (and its input flush), so its
        # instant banner is not lost: no retry.
        ref, ref_raw, payloads = run(serve("--clock", "lockstep", "--ts", "0.02"))
        fw, fw_raw, _ = run(firmware("aeroshield_mcu.elf", "--clock", "lockstep", "--ts", "0.02"))
        self.assertEqual(len(ref), len(fw))
        worst = 0.0
        for k, (a, b) in enumerate(zip(ref, fw)):
            self.assertEqual(ref_raw[k][8:12], fw_raw[k][8:12], f"echo of packet {k}")
            if k > 0:
                self.assertEqual(fw_raw[k][8:12], payloads[k - 1])
            if k > 1:  # the first dt also holds how long after Serial.begin the boot packet was stamped
                self.assertLessEqual(abs(a.dt - b.dt), 100, f"packet {k}: dt {a.dt} vs {b.dt} us")
                self.assertLessEqual(abs(b.dt - 20000), 100)
            self.assertEqual(a.potentiometer, b.potentiometer, f"packet {k}")
            diff = abs(a.output - b.output)
            worst = max(worst, diff)
            self.assertLessEqual(diff, SENSOR_STEP_DEG + TIMING_TOL_DEG,
                                 f"packet {k}: serve {a.output:.4f} deg, firmware {b.output:.4f} deg")
        # The trace went somewhere: the comparison is not of two pendulums at rest.
        self.assertGreater(max(p.output for p in fw), 20.0)
        print(f"worst angle difference {worst:.4f} deg over {len(fw)} packets")


if __name__ == "__main__":
    firmware_fixture.main()
