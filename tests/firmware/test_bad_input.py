#!/usr/bin/env python3
"""Bad input to `hilbench firmware`: a missing, empty or corrupt image, an image of the wrong kind, a
wrong --mcu, and a firmware that never opens its UART. Each is one clear message naming what is wrong,
a non-zero exit well within the test's time, and no pty link left behind. The HEX build of the sketch
is the positive control: it boots and answers like the ELF."""
import os
import shutil
import subprocess
import tempfile
import unittest

import firmware_fixture
from firmware_fixture import image, run_hilbench
import serial  # after firmware_fixture: it skips (exit 77) without pyserial

from hilbench_client.host import AeroShieldHost


class BadInput(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="hilbench-fw-bad-")
        self.link = os.path.join(self.dir, "x.tty")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, name, data):
        path = os.path.join(self.dir, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    def expect_error(self, args, *fragments, code=2, link=True):
        clock = [] if "--clock" in args else ["--clock", "lockstep"]
        result = run_hilbench("firmware", *(["--link", self.link] if link else []), *clock, *args, timeout=60)
        self.assertEqual(result.returncode, code, result.stdout + result.stderr)
        ours = [line for line in result.stderr.splitlines() if line.startswith("hilbench firmware: ")]
        message = ours[-1] if ours else result.stderr
        self.assertTrue(message.startswith("hilbench firmware: "), message)
        for fragment in fragments:
            self.assertIn(fragment, message)
        self.assertFalse(os.path.lexists(self.link), "no link is left behind")
        return result

    def test_missing_file(self):
        self.expect_error(["--elf", os.path.join(self.dir, "nope.elf")], "nope.elf: no such file")

    def test_empty_file(self):
        self.expect_error(["--elf", self.write("empty.elf", b"")], "empty.elf: empty file")

    def test_truncated_elf(self):
        with open(image("aeroshield_mcu.elf"), "rb") as f:
            head = f.read(100)
        self.expect_error(["--elf", self.write("cut.elf", head)], "cut.elf: corrupt ELF file")

    def test_elf_of_another_machine(self):
        self.expect_error(["--elf", "/bin/true"], "not a 32-bit little-endian ELF, so not built for the AVR")

    def test_hex_given_as_elf_and_elf_as_hex(self):
        self.expect_error(["--elf", image("aeroshield_mcu.hex")], "not an ELF file (it looks like Intel HEX: use --hex)")
        self.expect_error(["--hex", image("aeroshield_mcu.elf")], "this is an ELF file, not Intel HEX: use --elf")

    def test_corrupt_and_truncated_hex(self):
        with open(image("aeroshield_mcu.hex"), "rb") as f:
            lines = f.read().splitlines(keepends=True)
        bad = bytearray(lines[3])
        bad[12] = ord("0") if bad[12] != ord("0") else ord("1")
        corrupt = self.write("corrupt.hex", b"".join(lines[:3] + [bytes(bad)] + lines[4:]))
        self.expect_error(["--hex", corrupt], "corrupt.hex:4: checksum mismatch")
        self.expect_error(["--hex", self.write("cut.hex", b"".join(lines[:20]))], "no end-of-file record")
        self.expect_error(["--hex", self.write("text.hex", b"hello\n")], "text.hex:1: not an Intel HEX record")

    def test_wrong_mcu(self):
        self.expect_error(["--elf", image("aeroshield_mcu.elf"), "--mcu", "atmega9999"],
                          "--mcu atmega9999: simavr does not know this MCU")
        self.expect_error(["--elf", image("aeroshield_mcu.elf"), "--mcu", "atmega2560"],
                          "built for atmega328p (its avr-gcc device note), but --mcu is atmega2560")
        # A HEX file carries no device name; it still must fit the flash.
        self.expect_error(["--hex", image("aeroshield_mcu.hex"), "--mcu", "attiny13"], "do not fit the 1024 bytes of attiny13 flash")

    def test_bad_options(self):
        self.expect_error(["--elf", image("aeroshield_mcu.elf"), "--role", "robot"], "--role: expected device or controller")
        self.expect_error(["--elf", image("aeroshield_mcu.elf"), "--freq", "12"], "--freq: expected 1000..100000000 Hz")
        self.expect_error([], "give the image as --elf FILE or --hex FILE")
        self.expect_error(["--elf", image("pid_controller.elf"), "--role", "controller"],
                          "--role controller with --clock lockstep needs --in-process")
        self.expect_error(["--elf", image("aeroshield_mcu.elf"), "--in-process"], "--in-process is for --role controller")
        self.expect_error(["--elf", image("pid_controller.elf"), "--role", "controller", "--in-process"],
                          "--in-process has no tty: drop --link/--attach")
        self.expect_error(["--elf", image("pid_controller.elf"), "--role", "controller", "--record", "x.csv"],
                          "--record sets the in-process device: give --in-process")
        # A device at another speed than the controller's UART: refused at the first byte, both speeds named.
        self.expect_error(["--elf", image("pid_controller.elf"), "--role", "controller", "--in-process", "--plant",
                           "balboa-seed002-firmware", "--bootloader-ms", "0"],
                          "UART0 runs at 250000 baud, the device (protocol 'balboa-text') at 9600", code=1, link=False)

    def test_firmware_that_never_opens_the_uart_trips_the_watchdog(self):
        # Lockstep: the AVR runs from the host's open as fast as simavr can; 2 simulated seconds of Blink
        # pass in about a second, then the watchdog stops the run.
        proc = subprocess.Popen([firmware_fixture.HILBENCH, "firmware", "--elf", image("blink.elf"), "--link", self.link,
                                 "--clock", "lockstep", "--uart-timeout", "2"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            self.assertTrue(proc.stdout.readline().startswith("ready "))
            with serial.Serial(self.link, 250000, timeout=0.1):
                out, err = proc.communicate(timeout=60)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
        self.assertEqual(proc.returncode, 1, out + err)
        self.assertIn("hilbench firmware: error: watchdog: the firmware sent nothing on UART0 within 2", err)
        self.assertIn("stopped {", out, "the final counters are still printed")
        self.assertFalse(os.path.lexists(self.link))
        # Real clock, no host at all: the power-on boot trips it after 1 s of (wall-paced) simulated time.
        self.expect_error(["--elf", image("blink.elf"), "--uart-timeout", "1", "--clock", "real"],
                          "watchdog: the firmware sent nothing on UART0 within 1", code=1)

    def test_hex_image_boots_like_the_elf(self):
        proc = firmware_fixture.Process("firmware", "--hex", image("aeroshield_mcu.hex"), "--clock", "lockstep")
        with proc as fw:
            host = AeroShieldHost(timeout=5.0, banner_timeout=30.0)
            boot = host.open(fw.link)
            self.assertEqual(boot.dt, 0)
            self.assertEqual(host.step(10.0).control, 10.0)
            host.close()


if __name__ == "__main__":
    firmware_fixture.main()
