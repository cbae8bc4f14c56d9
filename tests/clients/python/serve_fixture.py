"""Starts and stops real `hilbench serve` processes for the Python client tests.

Every server runs in its own temporary directory (its pty link lives there), is stopped with SIGINT and
waited for, and must exit 0 having removed its link; a server that does not stop is killed and the test
fails. Exit status 77 means skipped (pyserial missing for this interpreter).
"""
import json
import os
import socket
import subprocess
import sys

try:
    import serial  # noqa: F401
except ImportError:
    print("SKIP: pyserial is not installed for", sys.executable, "(Debian: apt install python3-serial)")
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
CLIENT_DIR = os.path.join(SOURCE, "clients", "python")
EXAMPLES = os.path.join(CLIENT_DIR, "examples")
sys.path.insert(0, CLIENT_DIR)
sys.path.insert(0, os.path.join(SOURCE, "tests", "support"))
from hilbench_process import HilbenchProcess  # noqa: E402

HILBENCH = None  # set by main() from argv[1]


class Server(HilbenchProcess):
    """`hilbench serve` with a pty link (default), --tcp or --rfc2217, as a context manager
    (tests/support/hilbench_process.py: SIGINT stop, `stopped` counters, link and directory checks)."""

    def __init__(self, *args, tcp=False, rfc2217=False, boot_ms=100, control=False):
        opts = ["--boot-ms", str(boot_ms), "--no-realtime"] + (["--tcp", "127.0.0.1:0"] if tcp else []) + \
            (["--rfc2217", "127.0.0.1:0"] if rfc2217 else [])
        if control:
            opts += ["--control", "127.0.0.1:0"]
        super().__init__(HILBENCH, "serve", *opts, *args, link=not (tcp or rfc2217), prefix="hilbench-pyclient-",
                         stop_timeout_s=20)
        self.url = None           # the link path, socket://127.0.0.1:PORT or rfc2217://..., once ready
        self.control_port = None  # with control=True, once ready

    def start(self):
        super().start()
        words = self.ready.split()
        self.url = words[1]
        self.control_port = int(words[-1].rsplit(":", 1)[1]) if "control" in words else None
        return self

    def control(self, request):
        """One JSON request on the control channel; returns the parsed response."""
        with socket.create_connection(("127.0.0.1", self.control_port), timeout=10) as s:
            s.sendall((json.dumps(request) + "\n").encode())
            reply = s.makefile("r").readline()
        return json.loads(reply)


def run_example(name, *args, cwd, timeout=120):
    """Runs examples/NAME with this interpreter; returns the CompletedProcess (text)."""
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, name)] + list(args), cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def main():
    """argv: HILBENCH [unittest args...]"""
    global HILBENCH
    import unittest
    if len(sys.argv) < 2:
        sys.exit("usage: TEST.py PATH/TO/hilbench [unittest selection]")
    HILBENCH = sys.argv[1]
    unittest.main(module="__main__", argv=[sys.argv[0]] + sys.argv[2:], verbosity=2)
