#!/usr/bin/env python3
"""The AeroShield MCU sketch (clients/firmware/aeroshield_mcu) in simavr, driven by the Python client
exactly as a lab script drives the board: the banner and boot packet after the reset that opening the port
causes, a bit-exact echo of every command (NaN payloads included), the time fields of the real firmware
(micros() in 4 us steps, dt = time difference), and the PID example settling as it does against
`hilbench serve`."""
import csv
import math
import os
import struct
import unittest

import firmware_fixture
from firmware_fixture import firmware, run_example, serve

from hilbench_client.host import AeroShieldHost


def raw_command(host, payload):
    """Sends 4 raw bytes (not necessarily a float the client would encode) and returns the raw reply."""
    host.port.write(payload)
    host.last_sent = payload
    return host._read_packet(b"", "the reply to raw bytes " + payload.hex())


class DeviceSketch(unittest.TestCase):
    def test_banner_boot_packet_and_bit_exact_echo_in_real_time(self):
        with firmware() as fw:
            host = AeroShieldHost(timeout=2.0, banner_timeout=15.0)
            boot = host.open(fw.link)
            self.assertEqual(boot.dt, 0)
            self.assertEqual(host.last_raw[8:12], bytes(4), "the boot packet's control field is 0.0")
            self.assertEqual(boot.potentiometer, 50.0, "the knob's default, through the 10-bit ADC: 512 * 100 / 1024")
            self.assertLess(abs(boot.output), 1.0, "the angle is relative to the boot angle (the beeps nudge it)")
            self.assertEqual(boot.time % 4, 0, "micros() counts in 4 us steps at 16 MHz")
            # ~1.6 s of setup() (calibration, beeps) before the boot packet, as on the device.
            self.assertGreater(boot.time, 1_500_000)
            self.assertLess(boot.time, 1_800_000)

            previous = boot.time
            payloads = [struct.pack("<f", u) for u in (0.0, 12.5, 100.0, 101.0, -5.0, 1e10, 33.3)]
            payloads += [bytes.fromhex("0100c07f"), bytes.fromhex("0000807f"), bytes.fromhex("deadbeef")]
            for payload in payloads:
                packet = raw_command(host, payload)
                self.assertEqual(host.last_raw[8:12], payload, f"echo of {payload.hex()}")
                self.assertEqual(packet.time % 4, 0)
                self.assertEqual(packet.dt, (packet.time - previous) & 0xFFFFFFFF)
                self.assertGreater(packet.dt, 0)
                # The motor write and the stamp right after it: tens of microseconds of firmware.
                self.assertTrue(16 <= packet.control_time - packet.time <= 400, packet)
                self.assertEqual(packet.potentiometer, 50.0)
                previous = packet.time
            host.close()
            fw.stop()
        self.assertEqual(fw.stopped["resets"], 2, "power-on plus the host's open")
        self.assertEqual(fw.stopped["uart_rx_bytes"], 4 * len(payloads))
        self.assertGreater(fw.stopped["i2c_reads"], len(payloads))

    def test_a_remote_host_opens_the_firmware_over_rfc2217(self):
        # `--rfc2217`: pyserial's rfc2217:// client in front of the real sketch; raising DTR in open()
        # resets the AVR (the banner follows), and the echo is bit-exact through Telnet's 0xFF doubling.
        with firmware("aeroshield_mcu.elf", "--rfc2217", "127.0.0.1:0", link=False) as fw:
            url = fw.ready.split()[1]
            self.assertTrue(url.startswith("rfc2217://127.0.0.1:"), fw.ready)
            host = AeroShieldHost(timeout=2.0, banner_timeout=15.0)
            boot = host.open(url)
            self.assertEqual(boot.dt, 0)
            payloads = [struct.pack("<f", u) for u in (0.0, 12.5, 33.3)] + [bytes.fromhex("ff00ff3f"), bytes.fromhex("12ffff41")]
            for payload in payloads:
                raw_command(host, payload)
                self.assertEqual(host.last_raw[8:12], payload, f"echo of {payload.hex()}")
            host.close()
            fw.stop()
        self.assertEqual(fw.stopped["resets"], 2, "power-on plus DTR raised by the client's open")
        self.assertEqual(fw.stopped["uart_rx_bytes"], 4 * len(payloads))

    def test_bus_and_wire_timing_match_the_seed_in_simulated_time(self):
        # The sketch built for 115200 baud (the seed's measurement), in lockstep: simulated time only, so
        # the numbers are the firmware's own and the same on any machine. The AS5600 read is timed on the
        # bus (pointer-write START to read STOP) at Wire's 100 kHz; the cycle runs from the command's first
        # byte on the wire to the end of the 24-byte reply.
        with firmware("aeroshield_mcu_115200.elf", "--clock", "lockstep", "--ts", "0.02") as fw:
            host = AeroShieldHost(timeout=5.0, banner_timeout=30.0)
            host.open(fw.link, baud=115200)
            for k in range(20):
                host.step(10.0 + k)
            host.close()
            fw.stop()
        s = fw.stopped
        self.assertAlmostEqual(s["uart_baud"], 16e6 / (8 * 17), places=3, msg="UBRR0 16 with U2X0: 117647 baud")
        self.assertEqual(s["exchanges"], 20)
        # Seed: 546.3 us on the oscilloscope. 29 + 20 SCL periods of 10 us plus the Wire library's code.
        self.assertTrue(530 <= s["i2c_read_us_mean"] <= 560, s)
        # Seed: 3156 us. 4 + 24 frames of 10 bits at 117647 baud are 2380 us of it (11 bits, as simavr
        # counts a frame without our correction, would be 2618 us and a cycle of about 3400 us).
        self.assertTrue(3100 <= s["exchange_us_mean"] <= 3250, s)

    def test_pid_example_settles_in_lockstep_like_serve(self):
        steps, step_s = "30,50", "4"
        results = {}
        for name, start in (("serve", lambda: serve("--clock", "lockstep", "--ts", "0.02")),
                            ("firmware", lambda: firmware("aeroshield_mcu.elf", "--clock", "lockstep", "--ts", "0.02"))):
            # serve defers a lockstep open until pyserial has finished open(): no banner race to retry.
            with start() as p:
                prefix = os.path.join(p.dir, "pid")
                result = run_example("pid.py", p.link, "--steps", steps, "--step-s", step_s, "--no-pacing",
                                     "--out", prefix, cwd=p.dir, timeout=150)
                p.stop()
                self.assertEqual(result.returncode, 0, f"{name}: {result.stdout}{result.stderr}")
                self.assertIn("PASS", result.stdout, name)
                with open(prefix + ".csv", newline="") as f:
                    results[name] = list(csv.DictReader(f))
        a, b = results["serve"], results["firmware"]
        self.assertEqual(len(a), len(b))
        # Same controller, same plant, same sensor model: the closed loops agree closely (the sketch's
        # own instruction timing differs from serve's model by some microseconds per cycle).
        worst = max(abs(float(x["angle_deg"]) - float(y["angle_deg"])) for x, y in zip(a, b))
        self.assertLess(worst, 1.5, f"closed-loop angle traces differ by up to {worst:.3f} deg")
        # Settled at 50 deg the loop still hovers by a few sensor codes (0.066 deg each: the integrator
        # against the friction), and two hovering loops need not be in phase: at most 6 codes apart.
        for x, y in zip(a[-25:], b[-25:]):
            self.assertLess(abs(float(x["angle_deg"]) - float(y["angle_deg"])), 0.4)
        self.assertTrue(all(math.isfinite(float(r["angle_deg"])) for r in b))


if __name__ == "__main__":
    firmware_fixture.main()
