#!/usr/bin/python3
"""A host script as a student writes it (Debian's pyserial): open the port, wait for the banner and
the boot packet, then send one 4-byte float command every 20 ms and read each 24-byte reply.
stdin lines "u VALUE" change the command, "quit" stops; stdout gets one JSON line per 5 packets
(the telemetry fields as the host decoded them), for the browser test to compare with the page."""
import json
import struct
import sys
import threading
import time

import serial

PACKET = struct.Struct("<IfffII")  # time, output, control, potentiometer, control_time, dt
FIELDS = ("time", "output", "control", "potentiometer", "control_time", "dt")


def main():
    link, baud = sys.argv[1], int(sys.argv[2])
    command = {"u": 0.0, "run": True}

    def read_stdin():
        for line in sys.stdin:
            words = line.split()
            if words[:1] == ["u"]:
                command["u"] = float(words[1])
            elif words[:1] == ["quit"]:
                break
        command["run"] = False

    threading.Thread(target=read_stdin, daemon=True).start()
    port = serial.Serial(link, baud, timeout=5)
    banner = port.readline()
    boot = port.read(PACKET.size)
    if len(boot) != PACKET.size:
        print(json.dumps({"error": "no boot packet", "banner": banner.decode(errors="replace")}), flush=True)
        return 1
    print(json.dumps({"booted": True, "banner": banner.decode(errors="replace").strip()}), flush=True)
    count = 0
    next_t = time.monotonic()
    while command["run"]:
        next_t += 0.02
        port.write(struct.pack("<f", command["u"]))
        reply = port.read(PACKET.size)
        if len(reply) != PACKET.size:
            print(json.dumps({"error": "short reply", "bytes": len(reply)}), flush=True)
            return 1
        count += 1
        if count % 5 == 0:
            packet = dict(zip(FIELDS, PACKET.unpack(reply)))
            packet["n"] = count
            print(json.dumps(packet), flush=True)
        time.sleep(max(0.0, next_t - time.monotonic()))
    port.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
