#!/usr/bin/python3
"""Run one of the Octave client's test scripts (tests/clients/octave/*.m) against the AeroShield sketch
in simavr instead of `hilbench serve`: the same host code, the device's own firmware.

usage: run_octave_firmware_test.py OCTAVE_CLI HILBENCH FIRMWARE_DIR TEST.m [FIRMWARE_ARGS...]

Starts `HILBENCH firmware --elf FIRMWARE_DIR/aeroshield_mcu.elf --link TMP/dev.tty FIRMWARE_ARGS`, runs
Octave with HILBENCH_PORT etc. as tests/clients/octave/run_octave_test.py does, then stops the firmware
(SIGINT; it must print its `stopped` line, exit 0 and remove its link). Exit 77: octave-cli missing.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "clients", "octave"))
import run_octave_test  # noqa: E402  (its wait_ready/stop helpers)


def main(argv):
    if len(argv) < 5:
        print(__doc__)
        return 1
    octave, hilbench, fw_dir, script = argv[1], argv[2], argv[3], os.path.abspath(argv[4])
    if not octave or octave.endswith("NOTFOUND") or not shutil.which(octave):
        print("SKIP: octave-cli is not installed")
        return 77
    tmp = tempfile.mkdtemp(prefix="hilbench-octave-fw-")
    link = os.path.join(tmp, "dev.tty")
    proc = None
    try:
        proc = subprocess.Popen([hilbench, "firmware", "--elf", os.path.join(fw_dir, "aeroshield_mcu.elf"),
                                 "--link", link] + argv[5:], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        ready = run_octave_test.wait_ready(proc, 30)
        if ready is None or not ready.startswith("ready "):
            print("harness: hilbench firmware did not print its ready line:", ready, proc.stderr.read1().decode())
            return 1
        print("firmware:", ready.strip())
        env = dict(os.environ, HILBENCH_PORT=link, HILBENCH_CLIENT_DIR=os.path.join(SOURCE_DIR, "clients", "matlab"),
                   HILBENCH_SOURCE_DIR=SOURCE_DIR)
        started = time.monotonic()
        result = subprocess.run([octave, "--no-gui", "--norc", "--no-history", "--quiet", script],
                                env=env, cwd=tmp, timeout=240)
        print("octave: exit %d after %.1f s" % (result.returncode, time.monotonic() - started))
        problem = run_octave_test.stop(proc)
        if problem:
            print("harness: hilbench firmware", problem)
            return 1
        if os.path.lexists(link):
            print("harness: the firmware runner left its link behind")
            return 1
        return result.returncode
    except subprocess.TimeoutExpired:
        print("harness: octave did not finish within 240 s")
        return 1
    finally:
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
