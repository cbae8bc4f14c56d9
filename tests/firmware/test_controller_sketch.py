#!/usr/bin/env python3
"""The controller sketch (clients/firmware/pid_controller) in simavr plays the host: `hilbench firmware
--role controller --attach LINK` opens a running `hilbench serve`'s pty (which resets the emulated
AeroShield, like plugging the boards together), waits for its banner and boot packet, and closes a PID loop
at 20 ms over the serial line. The device's own record shows the pendulum settling at each reference
(30 deg, then 50 deg from 6 s), and every command echoed bit for bit. With --in-process the emulated device
runs in the same process on simavr's clock instead, in lockstep: the same loop, deterministic."""
import json
import os
import struct
import tempfile
import time
import unittest

import firmware_fixture
from firmware_fixture import Process, image, run_hilbench, serve
from hilbench_client import PacketRecord, read_record  # firmware_fixture puts clients/python on the path

TOL_DEG = 2.0


class ControllerSketch(unittest.TestCase):
    def test_controller_firmware_closes_the_loop_with_serve(self):
        with serve("--boot-ms", "800", "--record", "device.csv") as device:
            controller = Process("firmware", "--elf", image("pid_controller.elf"), "--role", "controller",
                                 "--attach", device.link, "--bootloader-ms", "0", directory=device.dir, link=False)
            with controller:
                # 0.8 s boot + 12 s of steps; the controller paces itself in simulated time.
                deadline = time.monotonic() + 60
                while time.monotonic() < deadline:
                    time.sleep(0.5)
                    if os.path.exists(os.path.join(device.dir, "device.csv")):
                        with open(os.path.join(device.dir, "device.csv")) as f:
                            if sum(1 for line in f if not line.startswith("#")) > 610:
                                break
                controller.stop()
            device.stop()
            rows = read_record(os.path.join(device.dir, "device.csv")).packets()
        self.assertGreater(len(rows), 500, "the controller sent a command every 20 ms")
        self.assertEqual(device.stopped["nonfinite_commands"], 0, "the controller never sent NaN/Inf")
        self.assertEqual(controller.stopped["resets"], 1, "the controller board boots once; the device resets")
        t0 = int(rows[0]["time"])
        t = [(int(r["time"]) - t0) * 1e-6 for r in rows]
        y = [float(r["output"]) for r in rows]
        # The echo: the device received floats the controller computed, each within 0..100 %.
        for r in rows:
            u = struct.unpack("<f", bytes.fromhex(r["rx_hex"].replace(" ", "")))[0]
            self.assertTrue(0.0 <= u <= 100.0, r)
        # Period: the controller's 20 ms millis() schedule, in simulated time paced to the wall (a loaded
        # machine that cannot keep simavr at real time stretches it; the loop must still close).
        periods = sorted(b - a for a, b in zip(t, t[1:]))
        self.assertTrue(0.018 <= periods[len(periods) // 2] <= 0.04, periods[len(periods) // 2])
        # The controller's own schedule is 50 commands per second of its time: command k is at k/50 s.
        settled_30 = y[200:295]   # 4.0 .. 5.9 s: settled at 30 deg
        settled_50 = y[500:600]   # 10 .. 12 s: settled at 50 deg after the step at 6 s
        self.assertGreaterEqual(len(settled_50), 100, f"trace too short: {len(y)} commands")
        self.assertLess(max(abs(v - 30.0) for v in settled_30), TOL_DEG, "settled at 30 deg 4 s after the start")
        self.assertLess(max(abs(v - 50.0) for v in settled_50), TOL_DEG, "settled at 50 deg 4 s after the step")

    def test_controller_firmware_closes_the_loop_with_an_in_process_device_in_lockstep(self):
        # --in-process: the emulated AeroShield runs in the same process, on simavr's clock, so lockstep is
        # allowed and the run is deterministic: the same seed gives the same device record, byte for byte.
        records = []
        with tempfile.TemporaryDirectory(prefix="hilbench-fw-inproc-") as d:
            for run in ("a", "b"):
                record = os.path.join(d, run + ".csv")
                result = run_hilbench("firmware", "--elf", image("pid_controller.elf"), "--role", "controller", "--in-process",
                                      "--clock", "lockstep", "--boot-ms", "800", "--bootloader-ms", "0", "--record", record,
                                      "--stop-after", "13", timeout=120)
                self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
                self.assertTrue(result.stdout.startswith("ready in-process aeroshield device"), result.stdout)
                stopped = json.loads(result.stdout.splitlines()[-1][len("stopped "):])
                with open(record, newline="") as f:
                    # Line 1, the header, says when the record was made; everything after it is the run.
                    records.append(f.read().split("\n", 1)[1])
                rerun = run_hilbench("rerun", record, timeout=120)
                self.assertEqual(rerun.returncode, 0, rerun.stdout + rerun.stderr)
        self.assertEqual(records[0], records[1], "lockstep: the same run twice gives the same record")
        device = stopped["device"]
        self.assertEqual(device["nonfinite_commands"], 0)
        self.assertEqual(device["framing_suspect"], 0, "each command arrives as one burst")
        rows = PacketRecord(records[0]).packets()
        # 0.8 s of device boot, then a command every 20 ms of the controller's millis(): 12.2 s of them.
        self.assertTrue(600 <= len(rows) <= 615, len(rows))
        t0 = int(rows[0]["time"])
        t = [(int(r["time"]) - t0) * 1e-6 for r in rows]
        periods = sorted(b - a for a, b in zip(t, t[1:]))
        self.assertTrue(0.0195 <= periods[len(periods) // 2] <= 0.0205, "simulated time: the controller's own 20 ms")
        y = [float(r["output"]) for r in rows]
        self.assertLess(max(abs(v - 30.0) for v in y[200:295]), TOL_DEG, "settled at 30 deg 4 s after the start")
        self.assertLess(max(abs(v - 50.0) for v in y[500:600]), TOL_DEG, "settled at 50 deg 4 s after the step")


if __name__ == "__main__":
    firmware_fixture.main()
