#!/usr/bin/env python3
"""A unit's twin, end to end: a "real unit" (hilbench serve with the AeroShield parameters perturbed by
+20 % / -15 %) is driven by the Python step-experiment host (clients/python/examples/logger.py) through
`hilbench tap`, which records; `hilbench identify` on that record must recover every perturbed parameter
within 3 %; the identified preset, served and driven by the same host script, must reproduce the
recorded angle with at least 95 % NRMSE fit.

Both serves run in lockstep (`--clock lockstep`, the host with --no-pacing), so the test does not depend
on the machine's speed: command k is taken to arrive k*ts after the boot packet on both runs.

    twin_e2e_test.py HILBENCH_BINARY
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
from hilbench_process import HilbenchProcess  # noqa: E402

HILBENCH = None
LOGGER = os.path.join(ROOT, "clients", "python", "examples", "logger.py")
FACTORS = {"thrust_a": 1.20, "gravity_b": 0.85, "viscous_c": 1.20, "coulomb_f": 0.85, "motor_tau_s": 1.20}
LEVELS = "0,12,18,8,16,14,0,15,10,0"  # the largest stays below the lift over the top (~20 % on this unit)
STEP_S = "3"


def nrmse_fit(measured, simulated):
    mean = sum(measured) / len(measured)
    err = math.sqrt(sum((m - s) ** 2 for m, s in zip(measured, simulated)))
    spread = math.sqrt(sum((m - mean) ** 2 for m in measured))
    return 100.0 * (1.0 - err / spread)


def run_host(link, prefix):
    subprocess.run([sys.executable, LOGGER, link, "--levels", LEVELS, "--step-s", STEP_S, "--ts", "0.02", "--no-pacing",
                    "--live-every", "0", "--out", prefix], check=True, timeout=300, stdout=subprocess.DEVNULL)
    with open(prefix + ".csv") as f:
        return [float(row["output"]) for row in csv.DictReader(f)]


class TwinEndToEnd(unittest.TestCase):
    def test_perturbed_unit_is_identified_and_its_twin_reproduces_it(self):
        with tempfile.TemporaryDirectory(prefix="hilbench-twin-") as work:
            with open(os.path.join(ROOT, "fixtures", "plants", "aeroshield.json")) as f:
                preset = json.load(f)
            truth = {}
            for name, factor in FACTORS.items():
                truth[name] = preset["params"][name] * factor
                preset["params"][name] = truth[name]
            preset["description"] = "a perturbed 'real unit' for the twin test"
            unit = os.path.join(work, "unit.json")
            with open(unit, "w") as f:
                json.dump(preset, f)
            record = os.path.join(work, "tap.csv")
            with HilbenchProcess(HILBENCH, "serve", "--plant", unit, "--clock", "lockstep", "--ts", "0.02",
                                 link_name="unit.tty", directory=work) as device:
                with HilbenchProcess(HILBENCH, "tap", "--device", device.link, "--record", record,
                                     link_name="host.tty", directory=work) as tap:
                    recorded = run_host(tap.link, os.path.join(work, "unit_run"))
            self.assertEqual(tap.stopped["packets"], len(recorded) + 2)  # + the boot packet and the closing 0 %

            twin = os.path.join(work, "twin.json")
            out = subprocess.run([HILBENCH, "identify", "--plant", "aeroshield", "--data", record, "--out", twin],
                                 check=True, capture_output=True, text=True, timeout=600).stdout
            report = json.loads(out)
            print(json.dumps({p["name"]: [p["value"], p["std_error"]] for p in report["params"]}), report["fit_percent"],
                  report["wall_s"], file=sys.stderr)
            for p in report["params"]:
                if p["name"] in truth:
                    self.assertAlmostEqual(p["value"], truth[p["name"]], delta=0.03 * truth[p["name"]], msg=p["name"])

            with HilbenchProcess(HILBENCH, "serve", "--plant", twin, "--clock", "lockstep", "--ts", "0.02",
                                 link_name="twin.tty", directory=work) as served:
                replayed = run_host(served.link, os.path.join(work, "twin_run"))
            fit = nrmse_fit(recorded, replayed)
            print(f"twin reproduces the unit's angle: {fit:.2f} % NRMSE", file=sys.stderr)
            self.assertGreaterEqual(fit, 95.0)


if __name__ == "__main__":
    HILBENCH = os.path.abspath(sys.argv.pop(1))
    unittest.main()
