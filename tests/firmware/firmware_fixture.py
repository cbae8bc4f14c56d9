"""Starts and stops real `hilbench firmware` (AVR image in simavr) and `hilbench serve` processes.

argv: HILBENCH FIRMWARE_DIR [unittest selection]. FIRMWARE_DIR holds the sketches built by
clients/firmware (aeroshield_mcu.elf, pid_controller.elf, blink.elf, ...). Every process runs in its own
temporary directory (its pty link lives there), is stopped with SIGINT and waited for, and must exit 0
having removed its link; one that does not stop is killed and the test fails. Exit 77: skipped
(pyserial missing for this interpreter).
"""
import os
import subprocess
import sys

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
sys.path.insert(0, os.path.join(SOURCE, "tests", "support"))
from hilbench_process import HilbenchProcess  # noqa: E402

HILBENCH = None      # set by main()
FIRMWARE_DIR = None  # set by main()


def image(name):
    return os.path.join(FIRMWARE_DIR, name)


class Process(HilbenchProcess):
    """A hilbench subcommand that prints `ready LINK -> SLAVE (...)`, as a context manager
    (tests/support/hilbench_process.py: SIGINT stop, `stopped` counters, link and directory checks)."""

    def __init__(self, subcommand, *args, link_name="aeroshield.tty", directory=None, link=True):
        super().__init__(HILBENCH, subcommand, *args, link_name=link_name, directory=directory, link=link,
                         prefix="hilbench-fw-", stop_timeout_s=30)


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
