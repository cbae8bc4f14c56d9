"""Starts and stops real `hilbench firmware` (AVR image in simavr) and `hilbench serve` processes.

argv: HILBENCH FIRMWARE_DIR [unittest selection]. FIRMWARE_DIR holds the sketches built by
clients/firmware (aeroshield_mcu.elf, pid_controller.elf, blink.elf, ...). Every process runs in its own
temporary directory (its pty link lives there), is stopped with SIGINT and waited for, and must exit 0
having removed its link; one that does not stop is killed and the test fails. Exit 77: skipped
(pyserial missing for this interpreter).
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile

try:
    import serial  # noqa: F401
except ImportError:
    print("SKIP: pyserial is not installed for", sys.executable, "(Debian: apt install python3-serial)")
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))
CLIENT_DIR = os.path.join(SOURCE, "clients", "python")
EXAMPLES = os.path.join(CLIENT_DIR, "examples")
sys.path.insert(0, CLIENT_DIR)

HILBENCH = None      # set by main()
FIRMWARE_DIR = None  # set by main()


def image(name):
    return os.path.join(FIRMWARE_DIR, name)


class Process:
    """A hilbench subcommand that prints `ready LINK -> SLAVE (...)`, as a context manager."""

    def __init__(self, subcommand, *args, link_name="aeroshield.tty", directory=None, link=True):
        self.owns_dir = directory is None
        self.dir = directory or tempfile.mkdtemp(prefix="hilbench-fw-")
        self.link = os.path.join(self.dir, link_name) if link else None
        self.cmd = [HILBENCH, subcommand] + (["--link", self.link] if link else []) + list(args)
        self.proc = None
        self.stopped = None
        self.stdout = ""
        self.stderr = ""
        self.ready = ""

    def __enter__(self):
        self.proc = subprocess.Popen(self.cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=self.dir)
        self.ready = self.proc.stdout.readline()
        if not self.ready.startswith("ready "):
            self.proc.kill()
            out, err = self.proc.communicate(timeout=20)
            self._cleanup()
            raise AssertionError(f"{self.cmd[1]} did not get ready: {self.ready!r} {out} {err}")
        return self

    def stop(self):
        if self.proc is None or self.proc.returncode is not None:
            return
        self.proc.send_signal(signal.SIGINT)
        try:
            out, self.stderr = self.proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.communicate(timeout=20)
            raise AssertionError(f"hilbench {self.cmd[1]} did not stop within 30 s of SIGINT")
        self.stdout = out
        lines = [line for line in out.splitlines() if line.startswith("stopped ")]
        self.stopped = json.loads(lines[-1][len("stopped "):]) if lines else None
        assert self.proc.returncode == 0, f"hilbench {self.cmd[1]} exited {self.proc.returncode}: {self.stderr}"
        assert self.link is None or not os.path.lexists(self.link), "the process removes its link at exit"

    def _cleanup(self):
        if self.owns_dir:
            shutil.rmtree(self.dir, ignore_errors=True)

    def __exit__(self, *exc):
        try:
            self.stop()
        finally:
            if self.proc is not None and self.proc.returncode is None:
                self.proc.kill()
                self.proc.communicate(timeout=20)
            self._cleanup()


def firmware(elf="aeroshield_mcu.elf", *args, **kw):
    """`hilbench firmware` running one of our sketches as the AeroShield's MCU."""
    return Process("firmware", "--elf", image(elf), *args, **kw)


def serve(*args, **kw):
    return Process("serve", "--no-realtime", *args, **kw)


def run_hilbench(*args, timeout=60):
    """One `hilbench ...` run to completion (bad-input cases); returns the CompletedProcess (text)."""
    return subprocess.run([HILBENCH] + list(args), capture_output=True, text=True, timeout=timeout)


def run_example(name, *args, cwd, timeout=120):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, name)] + list(args), cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def main():
    global HILBENCH, FIRMWARE_DIR
    import unittest
    if len(sys.argv) < 3:
        sys.exit("usage: TEST.py PATH/TO/hilbench FIRMWARE_DIR [unittest selection]")
    HILBENCH, FIRMWARE_DIR = sys.argv[1], sys.argv[2]
    unittest.main(module="__main__", argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
