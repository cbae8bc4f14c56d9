"""One real `hilbench SUBCOMMAND` process (serve, firmware, ...) for the script tests, as a context manager.

Shared by the Python client tests (tests/clients/python/serve_fixture.py), the firmware tests
(tests/firmware/firmware_fixture.py) and both Octave drivers (run_octave_test.py,
run_octave_firmware_test.py), so that every one of them starts and stops the bench the same way:

- it runs in a temporary directory (its own, removed at the end, unless `directory` is given), where its
  pty link lives;
- start waits for the first stdout line, which must be `ready ...`; anything else, or nothing within
  `ready_timeout_s`, kills it and raises;
- stop is SIGINT, as a user's Ctrl-C; it must then exit 0 within `stop_timeout_s`, print its final
  `stopped {json}` line (parsed into `.stopped`) and have removed its link. Otherwise it is killed and
  stop raises.

Failures raise HilbenchProcessError (an AssertionError, so a unittest reports it as a failure and the
Octave drivers print it as a harness failure).
"""
import json
import os
import select
import shutil
import signal
import subprocess
import tempfile
import time


class HilbenchProcessError(AssertionError):
    pass


class HilbenchProcess:
    """`HILBENCH SUBCOMMAND [--link DIR/LINK_NAME] ARGS...`; use `with`, or start()/stop()/close()."""

    def __init__(self, hilbench, subcommand, *args, link_name="aeroshield.tty", link=True,
                 directory=None, prefix="hilbench-", ready_timeout_s=60.0, stop_timeout_s=30.0):
        self.owns_dir = directory is None
        self.dir = directory or tempfile.mkdtemp(prefix=prefix)
        self.link = os.path.join(self.dir, link_name) if link else None
        self.subcommand = subcommand
        # It runs in self.dir: a relative path to the binary is taken from the caller's directory.
        if os.sep in hilbench:
            hilbench = os.path.abspath(hilbench)
        self.cmd = [hilbench, subcommand] + (["--link", self.link] if link else []) + list(args)
        self.ready_timeout_s = ready_timeout_s
        self.stop_timeout_s = stop_timeout_s
        self.proc = None
        self.ready = ""      # the ready line, without its newline
        self.stopped = None  # the parsed `stopped {...}` counters, after stop()
        self._stop_done = False
        self.stdout = ""     # everything after the ready line, after stop()
        self.stderr = ""

    # --- lifecycle ---------------------------------------------------------------------------------

    def start(self):
        # Binary pipes: the ready line is read with select() and os.read(), so that a process that
        # prints nothing cannot block the test beyond ready_timeout_s.
        try:
            self.proc = subprocess.Popen(self.cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=self.dir)
        except OSError as e:
            self.close()
            raise HilbenchProcessError(f"cannot start {self.cmd[0]}: {e}")
        line = self._first_line(self.ready_timeout_s)
        if line is None or not line.startswith("ready "):
            exited = self.proc.poll()
            if line == "" and exited is None:  # EOF: it is exiting; let it, for its exit code
                try:
                    exited = self.proc.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    pass
            out, err = self._kill()
            self.close()
            if line is None:
                what = f"no ready line within {self.ready_timeout_s:g} s"
            elif not line:
                what = f"it exited ({exited if exited is not None else 'closed its stdout'}) before its ready line"
            else:
                what = f"its first line is {line!r}"
            raise HilbenchProcessError(f"hilbench {self.subcommand} did not get ready ({what}): {out}{err}".rstrip())
        self.ready = line.rstrip("\n")
        return self

    def stop(self):
        """SIGINT, then the checks above. Idempotent; a process that already exited is only checked."""
        if self.proc is None or self._stop_done:
            return
        self._stop_done = True  # checked once: a failed stop is not retried by __exit__
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        try:
            out, err = self.proc.communicate(timeout=self.stop_timeout_s)
        except subprocess.TimeoutExpired:
            self._kill()
            raise HilbenchProcessError(f"hilbench {self.subcommand} did not stop within {self.stop_timeout_s:g} s of "
                                       "SIGINT (killed)")
        self.stdout, self.stderr = out.decode(errors="replace"), err.decode(errors="replace")
        if self.proc.returncode != 0:
            raise HilbenchProcessError(f"hilbench {self.subcommand} exited {self.proc.returncode}: "
                                       f"{self.stdout}{self.stderr}".rstrip())
        lines = [line for line in self.stdout.splitlines() if line.startswith("stopped ")]
        if not lines:
            raise HilbenchProcessError(f"hilbench {self.subcommand} printed no `stopped {{...}}` line at exit: "
                                       f"{self.stdout!r}")
        try:
            self.stopped = json.loads(lines[-1][len("stopped "):])
        except ValueError as e:
            raise HilbenchProcessError(f"hilbench {self.subcommand}: its `stopped` line is not JSON ({e}): {lines[-1]!r}")
        if self.link is not None and os.path.lexists(self.link):
            raise HilbenchProcessError(f"hilbench {self.subcommand} left its link {self.link} behind")

    def close(self):
        """Kills the process if it still runs and removes the directory if it is ours. Idempotent."""
        if self.proc is not None and self.proc.poll() is None:
            self._kill()
        if self.owns_dir:
            shutil.rmtree(self.dir, ignore_errors=True)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        try:
            self.stop()
        finally:
            self.close()

    # --- helpers -----------------------------------------------------------------------------------

    def _first_line(self, timeout_s):
        deadline = time.monotonic() + timeout_s
        line = b""
        fd = self.proc.stdout.fileno()
        while not line.endswith(b"\n"):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return None
            readable, _, _ = select.select([fd], [], [], min(remaining, 0.5))
            if readable:
                # One byte at a time: nothing after the ready line may be taken out of the pipe here.
                chunk = os.read(fd, 1)
                if not chunk:  # EOF: "" if it printed nothing at all
                    return line.decode(errors="replace")
                line += chunk
        return line.decode(errors="replace")

    def _kill(self):
        self.proc.kill()
        try:
            out, err = self.proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            return "", "(did not die within 20 s of SIGKILL)"
        return out.decode(errors="replace"), err.decode(errors="replace")
