#!/usr/bin/env python3
"""Benchmark of the AeroShield sketch in simavr (`hilbench firmware`), printed as a table. Not a test:
the speed numbers depend on the machine. The timing numbers are the firmware's own, on simulated time:

  - angle read: the AS5600 read on the TWI bus, from the START of the pointer write to the STOP of the
    2-byte read (what the seed's oscilloscope timed: 546.3 us at 100 kHz),
  - full cycle at 115200 baud (the sketch built with AEROSHIELD_BAUD=115200): host command start to the
    end of the 24-byte reply (seed: 3.156 ms), and the same at 250000,
  - simulation speed: simulated seconds per wall second, free-running (no host) and in a lockstep
    exchange with a pyserial host at 50 Hz.

usage: /usr/bin/python3 tests/firmware/bench_firmware.py build/hilbench build/clients/firmware [COMMANDS]
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "clients", "python"))
from hilbench_client.host import AeroShieldHost  # noqa: E402


def stopped_json(out):
    lines = [line for line in out.splitlines() if line.startswith("stopped ")]
    return json.loads(lines[-1][len("stopped "):])


def exchange(hilbench, elf, baud, commands):
    d = tempfile.mkdtemp(prefix="hilbench-fw-bench-")
    link = os.path.join(d, "a.tty")
    proc = subprocess.Popen([hilbench, "firmware", "--elf", elf, "--link", link, "--clock", "lockstep"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().startswith("ready ")
        host = AeroShieldHost(timeout=5.0, banner_timeout=60.0)
        host.open(link, baud=baud)
        t0 = time.monotonic()
        for k in range(commands):
            host.step(10.0 + (k % 10))
        wall = time.monotonic() - t0
        host.close()
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
        return stopped_json(out), wall
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
        shutil.rmtree(d, ignore_errors=True)


def free_run(hilbench, elf, seconds):
    d = tempfile.mkdtemp(prefix="hilbench-fw-bench-")
    try:
        out = subprocess.run([hilbench, "firmware", "--elf", elf, "--link", os.path.join(d, "a.tty"), "--clock",
                              "lockstep", "--no-reset-on-open", "--stop-after", str(seconds), "--uart-timeout", "1000", "--bootloader-ms", "0"],
                             capture_output=True, text=True, timeout=600).stdout
        return stopped_json(out)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def free_run_traced(hilbench, elf, seconds, extra, debugger=False):
    """The PID controller sketch against the in-process device in lockstep (free-running: both boards on
    simavr's clock), plain, with --vcd or with --gdb: with `debugger`, an avr-gdb attaches (it releases the --gdb-wait
    halt with `continue`) and stays attached, idle, until the run ends; the halted wait before it
    attached is not counted."""
    d = tempfile.mkdtemp(prefix="hilbench-fw-bench-")
    try:
        args = [hilbench, "firmware", "--elf", elf, "--role", "controller", "--in-process", "--clock", "lockstep",
                "--boot-ms", "200", "--stop-after", str(seconds)] + extra
        proc = subprocess.Popen(args, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            ready = proc.stdout.readline()
            gdb = None
            if debugger:
                port = ready.split(", gdb 127.0.0.1:")[1].split()[0]
                gdb = subprocess.Popen(["avr-gdb", "-batch", "-nx", "-ex", f"target remote 127.0.0.1:{port}", "-ex", "continue", elf],
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            out, _ = proc.communicate(timeout=600)
            if gdb:
                gdb.wait(timeout=60)
            s = stopped_json(out)
            s["speed"] = s["simulated_s"] / (s["wall_s"] - s.get("gdb_halted_wall_s", 0.0))
            return s
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
    finally:
        shutil.rmtree(d, ignore_errors=True)


def main():
    hilbench, fw_dir = sys.argv[1], sys.argv[2]
    commands = int(sys.argv[3]) if len(sys.argv) > 3 else 500
    s115, wall115 = exchange(hilbench, os.path.join(fw_dir, "aeroshield_mcu_115200.elf"), 115200, commands)
    s250, wall250 = exchange(hilbench, os.path.join(fw_dir, "aeroshield_mcu.elf"), 250000, commands)
    blink = free_run(hilbench, os.path.join(fw_dir, "blink.elf"), 20)
    booting = free_run(hilbench, os.path.join(fw_dir, "aeroshield_mcu.elf"), 1.5)
    # Issue 21: the cost of the debugging aids.
    mcu = os.path.join(fw_dir, "pid_controller.elf")
    plain = free_run_traced(hilbench, mcu, 5, [])
    traced = free_run_traced(hilbench, mcu, 5, ["--vcd", "trace.vcd"])
    debugged = free_run_traced(hilbench, mcu, 5, ["--gdb", "0", "--gdb-wait"], debugger=shutil.which("avr-gdb") is not None)

    print(f"AeroShield sketch in simavr, {commands} commands per run, lockstep ts 20 ms")
    print(f"{'quantity':52s} {'simavr':>12s} {'seed / serve':>14s}")
    print(f"{'AS5600 angle read on the bus (mean, us)':52s} {s115['i2c_read_us_mean']:12.1f} {'546.3':>14s}")
    print(f"{'  min .. max (us)':52s} {s115['i2c_read_us_min']:6.1f}..{s115['i2c_read_us_max']:<5.1f}")
    print(f"{'full cycle at 115200 (firmware UART ' + format(s115['uart_baud'], '.0f') + ' baud), mean us':52s} "
          f"{s115['exchange_us_mean']:12.1f} {'3156 / 3155.8':>14s}")
    print(f"{'  min .. max (us)':52s} {s115['exchange_us_min']:6.1f}..{s115['exchange_us_max']:<7.1f}")
    print(f"{'full cycle at 250000, mean us':52s} {s250['exchange_us_mean']:12.1f} {'~1780':>14s}")
    print(f"{'speed, free-running Blink (sim s / wall s)':52s} {blink['speed']:12.2f}")
    print(f"{'speed, sketch booting: I2C, PWM, plant (sim s / wall s)':52s} {booting['speed']:12.2f}")
    print(f"{'speed, lockstep with a pyserial host (sim s / wall s)':52s} {commands * 0.02 / wall250:12.2f}")
    print(f"{'simulated MHz, free-running Blink':52s} {blink['cycles'] / blink['wall_s'] / 1e6:12.1f}")
    print(f"{'speed, PID sketch + in-process device 5 s, plain':52s} {plain['speed']:12.2f}")
    print(f"{'  the same with --vcd (all groups)':52s} {traced['speed']:12.2f} {traced['speed'] / plain['speed']:13.2f}x")
    print(f"{'  the same with --gdb, avr-gdb attached idle':52s} {debugged['speed']:12.2f} {debugged['speed'] / plain['speed']:13.2f}x")


if __name__ == "__main__":
    main()
