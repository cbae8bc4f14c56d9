#!/usr/bin/python3
"""Run one of the Octave client's test scripts (tests/clients/octave/*.m) against the AeroShield sketch
in simavr instead of `hilbench serve`: the same host code, the device's own firmware.

usage: run_octave_firmware_test.py OCTAVE_CLI HILBENCH FIRMWARE_DIR TEST.m [FIRMWARE_ARGS...]
                                   [--like-serve TRACE.csv -- SERVE_ARGS...]

Starts `HILBENCH firmware --elf FIRMWARE_DIR/aeroshield_mcu.elf --link TMP/dev.tty FIRMWARE_ARGS`, runs
Octave with HILBENCH_PORT etc. as tests/clients/octave/run_octave_test.py does, then stops the firmware
(tests/support/hilbench_process.py: SIGINT; `stopped` line, exit 0, link removed, TMP removed).

With --like-serve, the same script also runs against `hilbench serve --boot-ms 100 SERVE_ARGS` (first),
both runs must pass, and the angle column of the TRACE.csv each wrote (t_s, angle_deg, command_pct) must
agree: same sample instants, |angle difference| <= TRACE_MAX_DEG everywhere and <= TRACE_END_DEG over
the last second. Exit 77: octave-cli missing.
"""
import csv
import io
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "clients", "octave"))
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "support"))
import run_octave_test  # noqa: E402  (serve() and run_octave())
from hilbench_process import HilbenchProcess, HilbenchProcessError  # noqa: E402

# Same controller, plant model and AS5600 quantisation (270/4096 = 0.066 deg a code); what differs is
# the sketch's own boot and timing (its boot packet already reads 0.26 deg = 4 codes where serve's reads
# 0; simavr's 88 us I2C read against serve's modelled 546 us; its UART timing), and the PID closed on the
# sampled angle carries that on. Lockstep makes both runs deterministic: measured 0.659 deg worst
# (10 codes, in the 60 -> 45 deg transient), mean 0.113 deg, 0.132 deg over the last second, identical
# in every run. The bounds leave 1.5x / 2.3x for legitimate model changes but catch a one-period timing
# error: serve's own trace shifted by one sample differs from itself by 1.32 deg.
TRACE_MAX_DEG = 1.0
TRACE_END_DEG = 0.3


def firmware(hilbench, fw_dir, fw_args):
    return HilbenchProcess(hilbench, "firmware", "--elf", os.path.abspath(os.path.join(fw_dir, "aeroshield_mcu.elf")), *fw_args,
                           link_name="dev.tty", prefix="hilbench-octave-fw-", stop_timeout_s=30)


def read_trace(text, name):
    rows = list(csv.DictReader(io.StringIO(text)))
    if not rows or set(rows[0]) != {"t_s", "angle_deg", "command_pct"}:
        raise HilbenchProcessError(f"{name}: the trace has no rows or not the columns t_s,angle_deg,command_pct")
    return [(float(r["t_s"]), float(r["angle_deg"])) for r in rows]


def compare(serve_trace, fw_trace):
    """None if the traces agree, else what differs. Prints the measured differences either way."""
    if len(serve_trace) != len(fw_trace):
        return f"{len(fw_trace)} samples from the sketch, {len(serve_trace)} from serve"
    if any(abs(a[0] - b[0]) > 1e-9 for a, b in zip(serve_trace, fw_trace)):
        return "the sample instants differ"
    diffs = [abs(a[1] - b[1]) for a, b in zip(serve_trace, fw_trace)]
    end = [d for (t, _), d in zip(serve_trace, diffs) if t >= serve_trace[-1][0] - 1.0 + 1e-9]
    worst, worst_end = max(diffs), max(end)
    at = serve_trace[diffs.index(worst)][0]
    print(f"trace: sketch vs serve over {len(diffs)} samples: worst |angle difference| {worst:.3f} deg "
          f"(at t = {at:.2f} s), mean {sum(diffs) / len(diffs):.3f} deg, last second {worst_end:.3f} deg")
    if worst > TRACE_MAX_DEG:
        return f"the angle traces differ by up to {worst:.3f} deg (bound {TRACE_MAX_DEG} deg) at t = {at:.2f} s"
    if worst_end > TRACE_END_DEG:
        return f"over the last second the angle traces differ by up to {worst_end:.3f} deg (bound {TRACE_END_DEG} deg)"
    return None


def main(argv):
    if len(argv) < 5:
        print(__doc__)
        return 1
    octave, hilbench, fw_dir, script = argv[1], argv[2], argv[3], os.path.abspath(argv[4])
    rest = argv[5:]
    serve_args, trace = None, None
    if "--like-serve" in rest:
        i = rest.index("--like-serve")
        if i + 2 >= len(rest) or rest[i + 2] != "--":
            print("usage: ... [FIRMWARE_ARGS...] --like-serve TRACE.csv -- SERVE_ARGS...")
            return 1
        trace, serve_args, rest = rest[i + 1], rest[i + 3:], rest[:i]
    if run_octave_test.octave_missing(octave):
        print("SKIP: octave-cli is not installed")
        return 77
    try:
        traces = {}
        if serve_args is not None:
            with run_octave_test.serve(hilbench, serve_args) as server:
                code, files = run_octave_test.run_octave(octave, script, server, collect=[trace])
            if code != 0:
                print(f"harness: {os.path.basename(script)} failed against serve (exit {code})")
                return code
            traces["serve"] = files.get(trace)
        with firmware(hilbench, fw_dir, rest) as fw:
            code, files = run_octave_test.run_octave(octave, script, fw, collect=[trace] if trace else [])
        if code != 0 or serve_args is None:
            return code
        traces["firmware"] = files.get(trace)
        for name, text in traces.items():
            if text is None:
                raise HilbenchProcessError(f"{os.path.basename(script)} wrote no {trace} against {name}")
        problem = compare(read_trace(traces["serve"], "serve"), read_trace(traces["firmware"], "firmware"))
        if problem:
            print("FAIL: the sketch's closed loop does not match serve's:", problem)
            return 1
        return 0
    except HilbenchProcessError as e:
        print("harness:", e)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
