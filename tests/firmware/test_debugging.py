#!/usr/bin/env python3
"""Issue 21: debugging firmware on the bench. avr-gdb (Debian gdb-avr) in batch mode against simavr's
GDB stub (`hilbench firmware --gdb 0 --gdb-wait`), and the --vcd trace of `hilbench firmware` and
`hilbench serve` read back with a strict VCD reader (vcd_reader.py) and checked against the packet
record, the host's own bytes and the bench's timing. Simulated time only (lockstep), so nothing depends
on the machine's speed. argv: HILBENCH FIRMWARE_DIR [unittest selection]."""
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import unittest

import firmware_fixture
from firmware_fixture import firmware, image, run_hilbench, serve
from vcd_reader import Vcd, i2c_conditions, uart_bytes, value_at

import hilbench_client
from hilbench_client.host import AeroShieldHost

AVR_GDB = shutil.which("avr-gdb")
MODELLED_I2C_US = 542.0  # the AS5600 read on the bus (docs/firmware.md: 542.0 us against the seed's 546.3)


def read_record(path):
    return hilbench_client.read_record(path).rows


def packet_bytes(row):
    """A record row's telemetry packet as it was sent (its tx_hex column)."""
    return bytes.fromhex(row["tx_hex"])


class Started:
    """A `hilbench firmware ... --stop-after S` run that ends by itself: started, its ready line read,
    waited for; killed (and the test failed) if it does not end in time."""

    def __init__(self, args, cwd):
        self.proc = subprocess.Popen([firmware_fixture.HILBENCH, "firmware"] + args, cwd=cwd, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True)
        self.ready = self.proc.stdout.readline()

    def finish(self, timeout=120):
        try:
            out, err = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.communicate()
            raise AssertionError(f"hilbench firmware did not finish within {timeout} s")
        lines = [l for l in out.splitlines() if l.startswith("stopped ")]
        if self.proc.returncode != 0 or not lines:
            raise AssertionError(f"hilbench firmware failed ({self.proc.returncode}): {out}{err}")
        import json
        return json.loads(lines[-1][len("stopped "):])

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()


def values_during(changes, begin, end):
    """Every value a signal holds in [begin, end]: the one it enters with and each change inside (the
    writer leaves out a sample equal to the value already there)."""
    return [value_at(changes, begin)] + [v for t, v in changes if begin < t <= end]


def check_modelled_trace(test, vcd, record, host_tx_name, device_prefix="device"):
    """The protocol-level device's side of a VCD against its --record: the bytes decoded from its TX line
    are the record's packets, the host's line carries the record's commands, each modelled I2C read lasts
    the model's time and the plant's angle at each read's latch is the record's true angle."""
    baud_bit_ns = 1e9 / 250000
    tx = bytes(b for _, b in uart_bytes(vcd.signal(device_prefix + ".uart.tx"), baud_bit_ns))
    banner = b"--- MCU starting ---\r\n"
    test.assertTrue(tx.startswith(banner), tx[:40])
    packets = b"".join(packet_bytes(r) for r in record)
    test.assertEqual(tx[len(banner):], packets, "the device's TX line decoded = the record's packets, byte for byte")
    commands = bytes(b for _, b in uart_bytes(vcd.signal(host_tx_name), baud_bit_ns))
    test.assertEqual(commands, b"".join(bytes.fromhex(r["rx_hex"]) for r in record if r["rx_hex"]),
                     "the host's TX line decoded = the record's commands")
    # The modelled I2C read window: high from START to STOP, one per packet.
    window = vcd.signal(device_prefix + ".i2c.read")
    rises = [t for t, v in window if v == 1]
    falls = [t for t, v in window if v == 0 and t > 0]
    test.assertEqual(len(rises), len(record))
    for begin, end in zip(rises, falls):
        test.assertLess(abs((end - begin) * 1e-3 - MODELLED_I2C_US), 10.0, (begin, end))
    theta = vcd.signal("plant.theta_rad")
    for row, begin, end in zip(record, rises, falls):
        inside = values_during(theta, begin, end)
        test.assertTrue(any(abs(v - float(row["theta_true_rad"])) <= 1e-12 for v in inside),
                        f"packet {row['packet']}: the angle during its I2C read {inside} vs the record's {row['theta_true_rad']}")


class Gdb(unittest.TestCase):
    def test_breakpoint_in_loop_reads_known_variables_and_detaches(self):
        if AVR_GDB is None:
            self.skipTest("avr-gdb not installed (Debian gdb-avr)")
        elf = image("pid_controller.elf")
        common = ["--elf", elf, "--role", "controller", "--in-process", "--clock", "lockstep", "--boot-ms", "200", "--stop-after", "6"]
        with tempfile.TemporaryDirectory(prefix="hilbench-gdb-") as d:
            plain = Started(common + ["--record", "plain.csv"], d)
            plain_stats = plain.finish()
            run = Started(common + ["--record", "debugged.csv", "--gdb", "0", "--gdb-wait"], d)
            try:
                self.assertIn("halted until a debugger continues", run.ready)
                port = run.ready.split(", gdb 127.0.0.1:")[1].split()[0]
                # simavr 1.6's stub has no detach packet (D): gdb's `disconnect` closes the connection, on
                # which the stub clears its breakpoints and lets the MCU run, which is a detach.
                gdb = subprocess.run([AVR_GDB, "-batch", "-nx", "-ex", f"target remote 127.0.0.1:{port}", "-ex", "break loop",
                                      "-ex", "continue", "-ex", "print y", "-ex", "print integral", "-ex", "continue",
                                      "-ex", "print next_ms - start_ms", "-ex", "delete", "-ex", "disconnect", elf],
                                     capture_output=True, text=True, timeout=60)
                debugged_stats = run.finish()
            finally:
                run.kill()
            out = gdb.stdout + gdb.stderr
            self.assertEqual(gdb.returncode, 0, out)
            self.assertEqual(out.count("Breakpoint 1, loop ()"), 2, out)
            plain_rec, debugged_rec = read_record(os.path.join(d, "plain.csv")), read_record(os.path.join(d, "debugged.csv"))
            # At the first loop(): y is the boot packet's angle, the integrator untouched; one period later
            # the schedule has moved by the sketch's 20 ms.
            values = [line.split(" = ", 1)[1] for line in out.splitlines() if line.startswith("$")]
            self.assertEqual(float(values[0]), float(debugged_rec[0]["output"]), out)
            self.assertEqual(float(values[1]), 0.0, out)
            self.assertEqual(int(values[2]), 20, out)
        self.assertGreaterEqual(debugged_stats["gdb_halts"], 2)
        self.assertEqual(debugged_stats["simulated_s"] > 5.99, True)
        # The run completes and settles as without the debugger. Not byte-identical: a halt splits the
        # hand-off of the controller's bytes to the in-process device at another point, which moves a
        # command's modelled arrival by a few cycles (0.2 us); the closed loop is the same.
        self.assertEqual(len(debugged_rec), len(plain_rec))
        self.assertEqual(debugged_stats["device"]["packets_sent"], plain_stats["device"]["packets_sent"])
        worst = max(abs(float(a["output"]) - float(b["output"])) for a, b in zip(plain_rec, debugged_rec))
        self.assertLess(worst, 0.2, f"angle traces differ by up to {worst} deg")
        final = float(debugged_rec[-1]["output"])
        self.assertLess(abs(final - 30.0), 3.0, f"settled at {final} deg, the first step is 30 deg")


class Trace(unittest.TestCase):
    def test_two_second_in_process_run_matches_its_record(self):
        with tempfile.TemporaryDirectory(prefix="hilbench-vcd-") as d:
            run = Started(["--elf", image("pid_controller.elf"), "--role", "controller", "--in-process", "--clock", "lockstep",
                           "--boot-ms", "200", "--stop-after", "2", "--record", "run.csv", "--vcd", "run.vcd"], d)
            stats = run.finish()
            vcd = Vcd(os.path.join(d, "run.vcd"))
            record = read_record(os.path.join(d, "run.csv"))
        self.assertEqual(stats["vcd_late_changes"], 0)
        self.assertGreater(len(record), 80)
        self.assertGreaterEqual(vcd.end_time, 2_000_000_000)
        check_modelled_trace(self, vcd, record, "device.uart.rx")
        # The controller's own UART0, as simavr saw it, carries the same commands.
        commands = bytes(b for _, b in uart_bytes(vcd.signal("mcu.uart0.tx"), 4000.0))
        self.assertEqual(commands, b"".join(bytes.fromhex(r["rx_hex"]) for r in record if r["rx_hex"]))

    def test_device_sketch_pins_and_buses_on_one_clock(self):
        # The AeroShield sketch as the board's MCU, driven over its pty; 2 s of simulated time at 100 Hz.
        with firmware("aeroshield_mcu.elf", "--clock", "lockstep", "--ts", "0.01", "--vcd", "board.vcd") as fw:
            import serial
            port = serial.Serial(fw.link, 250000, timeout=10)
            received = bytearray()
            banner = b"--- MCU starting ---\r\n"
            received += port.read(len(banner) + 24)
            commands = [struct.pack("<f", u) for u in [40.0] * 100 + [0.0] * 100]
            for c in commands:
                port.write(c)
                received += port.read(24)
            port.close()
            fw.stop()
            vcd = Vcd(os.path.join(fw.dir, "board.vcd"))
        s = fw.stopped
        self.assertEqual(s["vcd_late_changes"], 0)
        self.assertEqual(len(received), len(banner) + 24 * (1 + len(commands)))
        bit_ns = 1e9 / s["uart_baud"]
        tx = uart_bytes(vcd.signal("mcu.uart0.tx"), bit_ns)
        # The bytes of the last boot (opening the port resets the AVR, as an Uno's DTR does).
        self.assertEqual(bytes(b for _, b in tx)[-len(received):], bytes(received), "TX line decoded = what the host read")
        rx = uart_bytes(vcd.signal("mcu.uart0.rx"), bit_ns)
        self.assertEqual(bytes(b for _, b in rx), b"".join(commands))
        # Each AS5600 read, pointer-write START to read STOP as an oscilloscope on SDA/SCL times it.
        cond = i2c_conditions(vcd.signal("mcu.twi.sda"), vcd.signal("mcu.twi.scl"))
        starts_stops = [c for c in cond]
        reads = []
        k = 0
        while k + 3 < len(starts_stops):
            # write pointer: START .. STOP, then the read: START .. STOP
            (t0, a), (t1, b), (t2, c), (t3, e) = starts_stops[k:k + 4]
            if (a, b, c, e) == ("start", "stop", "start", "stop"):
                reads.append((t3 - t0) * 1e-3)
                k += 4
            else:
                k += 1
        self.assertGreaterEqual(len(reads), len(commands))
        for us in reads[-len(commands):]:
            self.assertLess(abs(us - MODELLED_I2C_US), 10.0, us)
        last = reads[-len(commands):]
        self.assertLess(abs(sum(last) / len(last) - s["i2c_read_us_mean"]), 10.0, (sum(last) / len(last), s))
        # PWM on D5 follows the commands: 40 % -> a duty the pin's edges show; 0 % -> low.
        duty = [v for t, v in vcd.signal("mcu.d5_duty")]
        self.assertIn(0, duty)
        self.assertTrue(any(v > 50 for v in duty), duty[:20])
        pin = vcd.signal("mcu.d5")
        self.assertGreater(len(pin), 500, "a PWM waveform, not a level")
        # The knob at 50 %: A3 converted at 2.5 V; and the plant's angle moved with the thrust.
        mv = [v for t, v in vcd.signal("mcu.adc.input_mv") if t > 0]
        self.assertTrue(mv and all(2490 <= v <= 2510 for v in mv), mv[:5])
        self.assertEqual({v for t, v in vcd.signal("mcu.adc.channel") if t > 0}, {3})
        theta = [v for t, v in vcd.signal("plant.theta_rad")]
        self.assertGreater(max(theta), 0.3, "40 % thrust for a second lifts the pendulum")
        # The AS5600 reads decoded from the bus: 12-bit angles (the writer keeps only changes of value).
        angles = [v for t, v in vcd.signal("mcu.twi.as5600.value") if t > 0]
        self.assertGreater(len(angles), 10, "the angle read changes as the pendulum rises")
        self.assertTrue(all(v <= 0x0FFF for v in angles), angles[:10])

    def test_serve_traces_the_modelled_device_against_its_record(self):
        with serve("--clock", "lockstep", "--ts", "0.02", "--record", "serve.csv", "--vcd", "serve.vcd") as p:
            host = AeroShieldHost(timeout=5.0, banner_timeout=30.0)
            host.open(p.link)
            for k in range(50):
                host.step(20.0 + k * 0.5)
            host.close()
            p.stop()
            vcd = Vcd(os.path.join(p.dir, "serve.vcd"))
            record = read_record(os.path.join(p.dir, "serve.csv"))
        self.assertEqual(p.stopped["vcd_late_changes"], 0)
        # serve's record starts at power-on; the host's open resets the MCU: the VCD has both boots.
        last_boot = max(i for i, r in enumerate(record) if r["boot"] == "1")
        self.assertGreaterEqual(len(record) - last_boot, 51)
        tx = uart_bytes(vcd.signal("device.uart.tx"), 4000.0)
        banner = b"--- MCU starting ---\r\n"
        all_packets = b"".join(packet_bytes(r) for r in record)
        self.assertEqual(bytes(b for _, b in tx).replace(banner, b""), all_packets)
        rises = [t for t, v in vcd.signal("device.i2c.read") if v == 1]
        falls = [t for t, v in vcd.signal("device.i2c.read") if v == 0 and t > 0]
        self.assertEqual(len(rises), len(record))
        for begin, end in zip(rises, falls):
            self.assertLess(abs((end - begin) * 1e-3 - MODELLED_I2C_US), 10.0)
        theta = vcd.signal("plant.theta_rad")
        for row, begin, end in zip(record, rises, falls):
            inside = values_during(theta, begin, end)
            self.assertTrue(any(abs(v - float(row["theta_true_rad"])) <= 1e-12 for v in inside), (row["packet"], inside, row["theta_true_rad"]))


class BadInput(unittest.TestCase):
    def check(self, args, *needles):
        r = run_hilbench(*args)
        self.assertNotEqual(r.returncode, 0, r.stdout)
        for n in needles:
            self.assertIn(n, r.stderr + r.stdout)

    def test_bad_debugging_options_are_refused_by_name(self):
        elf = image("pid_controller.elf")
        ctl = ["firmware", "--elf", elf, "--role", "controller", "--in-process", "--stop-after", "0.1"]
        self.check(ctl + ["--vcd", "x.vcd", "--vcd-signals", "uart,bogus"], "--vcd-signals", "bogus", "uart, i2c, plant")
        self.check(ctl + ["--vcd", "x.vcd", "--vcd-signals", "twi"], "--vcd-signals twi", "--role device")
        self.check(ctl + ["--vcd", "/nonexistent-dir/x.vcd"], "--vcd /nonexistent-dir/x.vcd", "No such file")
        self.check(ctl + ["--vcd-signals", "uart"], "--vcd-signals", "give --vcd")
        self.check(ctl + ["--gdb-wait"], "--gdb-wait", "--gdb PORT")
        self.check(ctl + ["--gdb", "notaport"], "--gdb notaport")
        self.check(ctl + ["--gdb", "10.255.255.1:0"], "--gdb 10.255.255.1:0", "cannot listen")
        self.check(["serve", "--gdb", "0"], "--gdb")
        self.check(["serve", "--vcd", "x.vcd", "--vcd-signals", "pwm"], "--vcd-signals pwm", "no AVR pins")
        # A port in use is refused, not shared.
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            s.listen(1)
            self.check(ctl + ["--gdb", str(s.getsockname()[1])], "cannot listen", "Address already in use")


if __name__ == "__main__":
    firmware_fixture.main()
