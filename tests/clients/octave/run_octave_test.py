#!/usr/bin/python3
"""Run one Octave test script against a real `hilbench serve` on a pty.

usage: run_octave_test.py OCTAVE_CLI HILBENCH TEST.m [--silent-pty] [--tcp] [-- SERVE_ARGS...]

Starts `HILBENCH serve --link TMP/dev.tty --boot-ms 100 SERVE_ARGS` (SERVE_ARGS default: --baud auto;
with --tcp, `--tcp 127.0.0.1:0` instead of the link, and HILBENCH_PORT is then tcp://127.0.0.1:PORT),
waits for its ready line, runs `OCTAVE_CLI TEST.m` in TMP with the environment below, then stops the
server (tests/support/hilbench_process.py: SIGINT, `stopped` line, exit 0, link removed, TMP removed).

  HILBENCH_PORT          the link
  HILBENCH_CONTROL_PORT  the control channel's port, when SERVE_ARGS open one (--control 127.0.0.1:0)
  HILBENCH_SILENT_PORT   with --silent-pty: a pty nobody ever writes to (a device that sends nothing)
  HILBENCH_CLIENT_DIR    clients/matlab, HILBENCH_SOURCE_DIR the repository

Exit code: Octave's (0 pass), 1 for a harness failure, 77 (skip) when OCTAVE_CLI is not installed.
The helpers below are also used by tests/firmware/run_octave_firmware_test.py.
"""
import os
import re
import shutil
import subprocess
import sys
import time

SKIP = 77
SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
OCTAVE_TIMEOUT_S = 240
sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "support"))
from hilbench_process import HilbenchProcess, HilbenchProcessError  # noqa: E402


def octave_missing(octave):
    return not octave or octave.endswith("NOTFOUND") or not shutil.which(octave)


def serve(hilbench, serve_args, tcp=False):
    """The server of these tests: a pty link (or with tcp, a TCP port) in its own temp dir, a 100 ms boot."""
    return HilbenchProcess(hilbench, "serve", "--boot-ms", "100", *(["--tcp", "127.0.0.1:0"] if tcp else []),
                           *serve_args, link_name="dev.tty", link=not tcp, prefix="hilbench-octave-",
                           stop_timeout_s=20)


def run_octave(octave, script, bench, extra_env=None, collect=()):
    """Runs `octave-cli SCRIPT` against the started process `bench` (a HilbenchProcess), with cwd = its
    temp dir, then stops it. Returns (Octave's exit code, {name: text} of the `collect` files the script
    wrote there). Harness failures raise HilbenchProcessError."""
    print(f"{bench.subcommand}: {bench.ready}")
    env = dict(os.environ, HILBENCH_PORT=bench.link or "", HILBENCH_CLIENT_DIR=os.path.join(SOURCE_DIR, "clients", "matlab"),
               HILBENCH_SOURCE_DIR=SOURCE_DIR)
    env.update(extra_env or {})
    control = re.search(r"control 127\.0\.0\.1:(\d+)", bench.ready)
    if control:
        env["HILBENCH_CONTROL_PORT"] = control.group(1)
    started = time.monotonic()
    try:
        result = subprocess.run([octave, "--no-gui", "--norc", "--no-history", "--quiet", script],
                                env=env, cwd=bench.dir, timeout=OCTAVE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise HilbenchProcessError(f"octave did not finish within {OCTAVE_TIMEOUT_S} s")
    print("octave: exit %d after %.1f s" % (result.returncode, time.monotonic() - started))
    files = {}
    for name in collect:
        path = os.path.join(bench.dir, name)
        if os.path.exists(path):
            with open(path) as f:
                files[name] = f.read()
    bench.stop()
    return result.returncode, files


def main(argv):
    if len(argv) < 4:
        print(__doc__)
        return 1
    octave, hilbench, script = argv[1], argv[2], os.path.abspath(argv[3])
    rest = argv[4:]
    silent = "--silent-pty" in rest
    tcp = "--tcp" in rest[:rest.index("--")] if "--" in rest else "--tcp" in rest
    serve_args = rest[rest.index("--") + 1:] if "--" in rest else ["--baud", "auto"]
    if octave_missing(octave):
        print("SKIP: octave-cli is not installed (Debian: apt-get install octave octave-instrument-control)")
        return SKIP

    silent_fds = ()
    try:
        extra_env = {}
        if silent:
            silent_fds = os.openpty()  # held open, never written: the slave stays silent
            extra_env["HILBENCH_SILENT_PORT"] = os.ttyname(silent_fds[1])
        with serve(hilbench, serve_args, tcp=tcp) as server:
            if tcp:  # "ready socket://127.0.0.1:PORT -> tcp (...)": the client's name for it is tcp://
                extra_env["HILBENCH_PORT"] = "tcp://" + server.ready.split()[1].split("://", 1)[1]
            code, _ = run_octave(octave, script, server, extra_env)
        return code
    except HilbenchProcessError as e:
        print("harness:", e)
        return 1
    finally:
        for fd in silent_fds:
            os.close(fd)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
