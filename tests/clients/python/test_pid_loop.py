#!/usr/bin/env python3
"""Acceptance: the Python client's PID example closes the loop against a real `hilbench serve` (real clock,
pty link): every reference step settles within +-2 deg within 5 s, and on every packet the echoed control
field is, bit for bit, the command sent, as seen both by the client and by the server's own record."""
import csv
import os
import struct
import subprocess
import unittest

import serve_fixture
from serve_fixture import Server, run_example
from hilbench_client import read_record

STEPS = (30.0, 60.0, 45.0)
STEP_S = 6.0
TOL_DEG, SETTLE_S = 2.0, 5.0


def settling_time(segment, reference):
    """Seconds from the segment's start after which the angle stays within the band; None if it ends outside."""
    t0 = float(segment[0]["t_s"])
    if abs(float(segment[-1]["angle_deg"]) - reference) > TOL_DEG:
        return None
    for row in reversed(segment):
        if abs(float(row["angle_deg"]) - reference) > TOL_DEG:
            return float(row["t_s"]) - t0
    return 0.0


class PidLoop(unittest.TestCase):
    def test_pid_settles_every_step_and_echo_is_exact(self):
        with Server("--record", "server.csv") as server:
            out_prefix = os.path.join(server.dir, "pid")
            result = run_example("pid.py", server.url, "--steps", ",".join(f"{s:g}" for s in STEPS),
                                 "--step-s", str(STEP_S), "--out", out_prefix, cwd=server.dir)
            server.stop()
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            self.assertIn("PASS", result.stdout)
            with open(out_prefix + ".csv", newline="") as f:
                rows = list(csv.DictReader(f))
            record = read_record(os.path.join(server.dir, "server.csv")).rows
            # The record of this real-clock run is enough to reproduce it: rerun replays it with no
            # host and no wall clock and gets every packet bit for bit.
            rerun = subprocess.run([serve_fixture.HILBENCH, "rerun", os.path.join(server.dir, "server.csv")],
                                   capture_output=True, text=True, timeout=120)
            self.assertEqual(rerun.returncode, 0, rerun.stdout + rerun.stderr)
            self.assertIn("packets identical (real-clock record of plant aeroshield", rerun.stdout)

        expected = int(round(len(STEPS) * STEP_S / 0.02))
        # Pacing may skip a sample on a loaded machine, never add one.
        self.assertGreater(len(rows), 0.8 * expected)
        self.assertLessEqual(len(rows), expected)

        # Every step settles (recomputed here from the log, not taken from the example's summary).
        for reference in STEPS:
            segment = [r for r in rows if float(r["reference_deg"]) == reference]
            self.assertGreater(float(segment[-1]["t_s"]) - float(segment[0]["t_s"]), STEP_S - 0.5)
            ts = settling_time(segment, reference)
            self.assertIsNotNone(ts, f"step to {reference} deg ends outside +-{TOL_DEG} deg")
            self.assertLessEqual(ts, SETTLE_S, f"step to {reference} deg settled only after {ts:.2f} s")

        # The echo equals the command on every packet, bit for bit: the client's view ...
        for r in rows:
            sent = struct.pack("<f", float(r["command_pct"])).hex()
            self.assertEqual(r["command_hex"], sent, r)
            self.assertEqual(r["echo_hex"], r["command_hex"], f"echo differs at t={r['t_s']}")
            self.assertTrue(0.0 <= float(r["command_pct"]) <= 100.0, r)
        # ... and the device's: the server received exactly these bytes, in order (plus the final 0 %).
        received = [p["rx_hex"].replace(" ", "").lower() for p in record if p["rx_hex"]]
        self.assertEqual(received[:len(rows)], [r["command_hex"] for r in rows])
        self.assertEqual(received[len(rows):], [struct.pack("<f", 0.0).hex()])
        self.assertEqual(server.stopped["commands"], len(rows) + 1)
        self.assertEqual(server.stopped["framing_suspect"], 0)

        # The plot is written when matplotlib is there, and the example says so either way.
        try:
            import matplotlib  # noqa: F401
            self.assertIn("plot " + out_prefix + ".png", result.stdout)
        except ImportError:
            self.assertIn("plot not written: matplotlib is not installed", result.stdout)


if __name__ == "__main__":
    serve_fixture.main()
