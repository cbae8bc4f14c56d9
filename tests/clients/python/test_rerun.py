#!/usr/bin/env python3
"""Acceptance of `hilbench rerun` on records made by real `hilbench serve` processes and the Python
client's examples: a lockstep PID record reruns to exit 0; one telemetry byte changed exits 1 naming the
packet and the field; another preset, a record without its header and a truncated header exit 2 saying
what is wrong; a real-clock record with control requests (a tap, a fault on and off, a reset) in it
reruns to exit 0."""
import json
import os
import subprocess
import threading
import time
import unittest

import serve_fixture
from serve_fixture import Server, run_example
from hilbench_client import read_record


def rerun(*args):
    return subprocess.run([serve_fixture.HILBENCH, "rerun", *args], capture_output=True, text=True, timeout=120)


def rewrite(path, out_path, edit):
    """Copies the record with edit(lines) applied to its list of lines."""
    with open(path) as f:
        lines = f.read().splitlines()
    with open(out_path, "w") as f:
        f.write("\n".join(edit(lines)) + "\n")
    return out_path


class Rerun(unittest.TestCase):
    def test_lockstep_pid_record_reruns_and_each_change_is_named(self):
        with Server("--clock", "lockstep", "--seed", "9", "--record", "rec.csv") as server:
            result = run_example("pid.py", server.url, "--steps", "30,45", "--step-s", "3", "--no-pacing",
                                 "--out", os.path.join(server.dir, "pid"), "--live-every", "0", cwd=server.dir)
            server.stop()
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            rec = os.path.join(server.dir, "rec.csv")
            record = read_record(rec)
            self.assertEqual(record.header["plant"], "aeroshield")
            self.assertEqual(record.header["options"]["seed"], 9)
            self.assertGreater(len(record.packets()), 290)

            ok = rerun(rec)
            self.assertEqual(ok.returncode, 0, ok.stdout + ok.stderr)
            self.assertIn(f"{len(record.rows)} packets identical (lockstep record of plant aeroshield, seed 9", ok.stdout)

            # One telemetry byte changed: byte 5 of packet 150 is inside the float 'output' (bytes 4..7).
            target = record.rows[150]["packet"]

            def flip(lines):
                out = []
                for line in lines:
                    cells = line.split(",")
                    if not line.startswith("#") and cells[0] == target:
                        raw = bytearray.fromhex(cells[3])
                        raw[5] ^= 0x40
                        cells[3] = raw.hex()
                        line = ",".join(cells)
                    out.append(line)
                return out
            bad = rerun(rewrite(rec, os.path.join(server.dir, "bad.csv"), flip))
            self.assertEqual(bad.returncode, 1, bad.stdout + bad.stderr)
            self.assertIn(f"packet {target} (line ", bad.stdout)
            self.assertIn("tx_hex byte 5 (field output)", bad.stdout)
            self.assertIn("(1 of ", bad.stdout)

            other = rerun(rec, "--plant", "furuta-seed000")
            self.assertEqual(other.returncode, 2, other.stdout + other.stderr)
            self.assertIn("recorded with plant 'aeroshield'", other.stderr)
            self.assertIn("is another plant", other.stderr)

            bare = rerun(rewrite(rec, os.path.join(server.dir, "bare.csv"), lambda lines: lines[1:]))
            self.assertEqual(bare.returncode, 2)
            self.assertIn("bare.csv:1: not a packet record with a header", bare.stderr)

            def drop_seed(lines):
                header = json.loads(lines[0][len("# hilbench record "):])
                del header["options"]["seed"]
                del header["hilbench"]
                return ["# hilbench record " + json.dumps(header)] + lines[1:]
            partial = rerun(rewrite(rec, os.path.join(server.dir, "partial.csv"), drop_seed))
            self.assertEqual(partial.returncode, 2)
            self.assertIn("lacks what a rerun needs: hilbench, options.seed", partial.stderr)

    def test_real_clock_record_with_control_requests_reruns_identically(self):
        with Server("--record", "rec.csv", control=True) as server:
            def poke():
                time.sleep(1.0)
                self.assertTrue(server.control({"cmd": "tap", "dtheta": 2.0})["ok"])
                time.sleep(0.5)
                self.assertTrue(server.control({"cmd": "fault", "name": "loop_jitter", "spec": "uniform:0:300"})["ok"])
                time.sleep(0.5)
                self.assertTrue(server.control({"cmd": "clear", "name": "loop_jitter"})["ok"])
                self.assertTrue(server.control({"cmd": "set", "params": {"viscous_c": 0.002}})["ok"])
            poker = threading.Thread(target=poke)
            poker.start()
            result = run_example("logger.py", server.url, "--levels", "0,30,10", "--step-s", "1.5",
                                 "--out", os.path.join(server.dir, "log"), "--live-every", "0", cwd=server.dir)
            poker.join()
            self.assertTrue(server.control({"cmd": "reset"})["ok"])
            time.sleep(0.3)
            server.stop()
            self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
            rec = os.path.join(server.dir, "rec.csv")
            record = read_record(rec)
            edits = [i["edit"]["control"]["cmd"] for i in record.inputs if i["kind"] == "edit"]
            self.assertEqual(edits, ["tap", "fault", "clear", "set", "reset"])
            ok = rerun(rec)
            self.assertEqual(ok.returncode, 0, ok.stdout + ok.stderr)
            self.assertIn("packets identical (real-clock record", ok.stdout)


if __name__ == "__main__":
    serve_fixture.main()
