#!/usr/bin/env python3
"""Acceptance: a 10-seat lab with 10 students' Python clients. Each runs the PID example against its own
seat at the same time (real clock, one `hilbench lab` process); every one settles and passes (generous
bounds: the scale is bench_density's), and the lab's stopped line has every seat's counters."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import serve_fixture
from serve_fixture import EXAMPLES

SEATS = 10


class TenSeatLab(unittest.TestCase):
    def test_ten_python_pid_clients_each_settle_on_their_own_seat(self):
        with tempfile.TemporaryDirectory(prefix="hilbench-lab-") as d:
            lab = subprocess.Popen([serve_fixture.HILBENCH, "lab", "--seats", str(SEATS), "--boot-ms", "300",
                                    "--link-dir", os.path.join(d, "lab"), "--no-realtime"],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            try:
                seats = []
                while True:
                    line = lab.stdout.readline()
                    if not line:
                        self.fail("the lab ended before its ready line: " + lab.stderr.read())
                    if line.startswith("seat "):
                        seats.append(line.split()[2])
                    if line.startswith("ready lab "):
                        self.assertEqual(line.split()[2], str(SEATS), line)
                        break
                self.assertEqual(len(seats), SEATS)
                hosts = []
                for i, link in enumerate(seats):
                    reference = 25 + 3 * i  # each student their own set point
                    hosts.append((reference, subprocess.Popen(
                        [sys.executable, os.path.join(EXAMPLES, "pid.py"), link, "--steps", str(reference), "--step-s", "7",
                         "--settle-s", "6", "--tol", "3", "--live-every", "0", "--out", os.path.join(d, f"pid{i}")],
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)))
                for reference, host in hosts:
                    out, _ = host.communicate(timeout=120)
                    self.assertEqual(host.returncode, 0, f"seat for {reference} deg: {out}")
                    self.assertIn("PASS", out)
            finally:
                lab.send_signal(2)
                out, err = lab.communicate(timeout=30)
            self.assertEqual(lab.returncode, 0, err)
            stopped = json.loads(out.splitlines()[-1][len("stopped "):])
            self.assertEqual(len(stopped["seats"]), SEATS)
            for name, counters in stopped["seats"].items():
                self.assertGreater(counters["commands"], 300, name)
                self.assertEqual(counters["framing_suspect"], 0, name)
            self.assertEqual(stopped["lab"]["pacing"], "batched")


if __name__ == "__main__":
    serve_fixture.main()
