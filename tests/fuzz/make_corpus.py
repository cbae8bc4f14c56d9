#!/usr/bin/env python3
"""Writes the seed corpora of the libFuzzer harnesses (tests/fuzz/corpus/<harness>/seed-*): valid examples
from fixtures/ and of what the tests send, in each harness's input format (see the comment at the top of
each tests/fuzz/fuzz_*.cpp). Run it after changing a harness's format or a fixture:

    tests/fuzz/make_corpus.py [--hilbench BUILD/hilbench]

With --hilbench, the packet records (rerun, identify) are made by running short lockstep scenarios with
that binary; without it the records already in the corpus are kept. Files named regress-* (inputs that
once found a bug, docs/reliability.md "Fuzzing") are never touched.
"""
import argparse
import json
import pathlib
import shutil
import struct
import subprocess
import tempfile

here = pathlib.Path(__file__).resolve().parent
root = here.parent.parent
fixtures = root / "fixtures"
corpus = here / "corpus"


def reset(harness):
    d = corpus / harness
    d.mkdir(parents=True, exist_ok=True)
    for f in d.glob("seed-*"):
        f.unlink()
    return d


def write(harness, name, data):
    if isinstance(data, str):
        data = data.encode()
    (corpus / harness / ("seed-" + name)).write_bytes(data)


def copy_fixtures(harness, folder, pattern="*.json"):
    reset(harness)
    for f in sorted((fixtures / folder).glob(pattern)):
        write(harness, f.name, f.read_bytes())


# --- serial RX: [plant] [flags] [host speed] then [op] [gap] [len] bytes... (fuzz_serial_rx.cpp) -----------
AERO, BALBOA, BALBOA_TEXT, FURUTA = range(4)
LOCKSTEP, BAUD_AUTO, BOOT0 = 1, 2, 4
HOST_BAUDS = [9600, 19200, 38400, 57600, 115200, 230400, 250000, 500000, 1000000, 2000000, 300, 74880]


def host_speed(baud):
    return 0 if baud is None else HOST_BAUDS.index(baud) + 1


def write_op(data, gap_ms=20):
    """A host write after gap_ms (units of 1 ms: op bits 3-4 = 1)."""
    return bytes([0 | (1 << 3), gap_ms, len(data)]) + data


def serial_rx():
    reset("fuzz_serial_rx")
    f32 = lambda x: struct.pack("<f", x)
    i16s = lambda a, b: struct.pack("<hh", a, b)
    aero = b"".join(write_op(f32(x)) for x in (0.0, 20.0, 40.0, 60.0, 100.0, -5.0))
    furuta = b"".join(write_op(f32(x)) for x in (0.0, 1.5, -3.0, 6.0))
    balboa = b"".join(write_op(i16s(a, b)) for a, b in ((0, 0), (100, 100), (-300, 300), (400, -400)))
    for clock, flag in (("real", 0), ("lockstep", LOCKSTEP)):
        write("fuzz_serial_rx", f"aeroshield-{clock}", bytes([AERO, flag | BOOT0, 0]) + aero)
        write("fuzz_serial_rx", f"furuta-{clock}", bytes([FURUTA, flag | BOOT0, 0]) + furuta)
        write("fuzz_serial_rx", f"balboa-{clock}", bytes([BALBOA, flag | BOOT0, 0]) + balboa)
        # The text sketch takes no commands: the host only listens (gaps of 200 ms, units of 20 ms).
        write("fuzz_serial_rx", f"balboa-text-{clock}", bytes([BALBOA_TEXT, flag | BOOT0, 0]) + bytes([2 << 3, 10, 0]) * 5)
        write("fuzz_serial_rx", f"aeroshield-{clock}-host-at-115200", bytes([AERO, flag | BOOT0, host_speed(115200)]) + aero)
        write("fuzz_serial_rx", f"aeroshield-{clock}-baud-auto-115200", bytes([AERO, flag | BOOT0 | BAUD_AUTO, host_speed(115200)]) + aero)
    # A command split over two writes and two commands in one; bytes during a 50 ms boot; a reset, a reopen
    # and a host that corrects its speed.
    split = write_op(f32(30.0)[:2], 20) + write_op(f32(30.0)[2:], 0) + write_op(f32(10.0) + f32(20.0))
    write("fuzz_serial_rx", "aeroshield-split-commands", bytes([AERO, BOOT0, 0]) + split)
    write("fuzz_serial_rx", "aeroshield-50ms-boot", bytes([AERO, 0, 0]) + bytes([2 << 3, 1, 0]) + aero)
    events = write_op(f32(20.0)) + bytes([6, 0, 0]) + write_op(f32(20.0)) + bytes([5, 0, 0]) + write_op(f32(20.0))
    write("fuzz_serial_rx", "aeroshield-reset-reopen", bytes([AERO, BOOT0, 0]) + events)
    write("fuzz_serial_rx", "aeroshield-speed-corrected",
          bytes([AERO, BOOT0, host_speed(9600)]) + write_op(f32(20.0)) + bytes([7, 0, HOST_BAUDS.index(250000)]) + aero)


# --- control: NDJSON requests, "#plant NAME" / "#token T" first (fuzz_control.cpp) ---------------------------
def control():
    reset("fuzz_control")
    lines = lambda *requests: "".join(json.dumps(r) + "\n" for r in requests)
    write("fuzz_control", "state", lines({"cmd": "state"}))
    write("fuzz_control", "aeroshield-edits", lines(
        {"cmd": "set", "params": {"thrust_a": 20.0}}, {"cmd": "set", "state": {"theta_rad": 0.5}},
        {"cmd": "set", "potentiometer": 40}, {"cmd": "tap", "dtheta": 2.0}, {"cmd": "tap", "impulse": 0.001},
        {"cmd": "torque", "value": 0.01, "for_s": 0.05}, {"cmd": "hold", "theta": 0.3}, {"cmd": "release"},
        {"cmd": "reset"}, {"cmd": "reset_timing"}, {"cmd": "state"}))
    write("fuzz_control", "aeroshield-faults", lines(
        {"cmd": "fault", "name": "tx_drop", "probability": 0.5}, {"cmd": "fault", "name": "loop_jitter", "spec": "uniform:0:400"},
        {"cmd": "fault", "name": "garbage", "bytes": 7}, {"cmd": "clear", "name": "tx_drop"}, {"cmd": "clear", "name": "loop_jitter"}))
    write("fuzz_control", "furuta", "#plant furuta-seed000\n" + lines(
        {"cmd": "set", "state": {"alpha_rad": 3.0}}, {"cmd": "tap", "dtheta": 1.0}, {"cmd": "state"}))
    write("fuzz_control", "balboa-text", "#plant balboa-seed002-firmware\n" + lines({"cmd": "state"}, {"cmd": "reset"}))
    write("fuzz_control", "token", "#token s3cret\n" + lines({"cmd": "state"}, {"cmd": "state", "token": "s3cret"},
                                                          {"cmd": "reset", "token": "wrong"}))
    write("fuzz_control", "bad-requests", '{"cmd":\n[1,2]\n{"cmd":"nope"}\n{"cmd":"set","params":{"no_such":1}}\n'
                                          '{"cmd":"torque","value":"x"}\n{}\n')


# --- dashboard HTTP: one connection's bytes (fuzz_http.cpp); WebSocket: [mode] frames (fuzz_websocket.cpp) ---
UPGRADE = ("GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
           "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n")


def http():
    reset("fuzz_http")
    get = lambda path, extra="": f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n{extra}\r\n"
    write("fuzz_http", "page", get("/") + get("/app.js") + get("/style.css", "Connection: close\r\n"))
    write("fuzz_http", "info", get("/info?x=1", "Connection: close\r\n"))
    write("fuzz_http", "head-and-404", f"HEAD / HTTP/1.1\r\nHost: x\r\n\r\n" + get("/nope", "Connection: close\r\n"))
    write("fuzz_http", "post", "POST /info HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello" + get("/lab.html"))
    write("fuzz_http", "chunked", "GET / HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n")
    write("fuzz_http", "http10", "GET /info HTTP/1.0\r\n\r\n")
    write("fuzz_http", "upgrade-wrong-path", UPGRADE.replace("/ws", "/other"))
    write("fuzz_http", "upgrade-and-frame", UPGRADE + frame(b'{"cmd":"state"}').decode("latin-1"))


def frame(payload, opcode=0x1, fin=True):
    """A client frame with the zero mask (the payload reads as itself)."""
    head = bytes([(0x80 if fin else 0) | opcode])
    n = len(payload)
    if n < 126:
        head += bytes([0x80 | n])
    elif n < 65536:
        head += bytes([0x80 | 126]) + struct.pack(">H", n)
    else:
        head += bytes([0x80 | 127]) + struct.pack(">Q", n)
    return head + b"\0\0\0\0" + payload


def websocket():
    reset("fuzz_websocket")
    msg = lambda r: frame(json.dumps(r).encode())
    write("fuzz_websocket", "actions", b"\0" + msg({"id": 1, "cmd": "state"}) + msg({"id": 2, "cmd": "tap", "dtheta": 1.0})
          + msg({"id": 3, "cmd": "set", "potentiometer": 50}) + msg({"cmd": "reset"}) + frame(b"", 0x8))
    write("fuzz_websocket", "token", b"\1" + msg({"cmd": "state"}) + msg({"cmd": "hello", "token": "wrong"})
          + msg({"cmd": "hello", "token": "fuzz-token"}) + msg({"id": 9, "cmd": "state"}))
    write("fuzz_websocket", "fragmented", b"\0" + frame(b'{"cmd":', 0x1, False) + frame(b'"state"}', 0x0, True))
    write("fuzz_websocket", "ping-binary-bad", b"\0" + frame(b"hi", 0x9) + frame(b"\x01\x02", 0x2) + frame(b"{nope")
          + frame(b"[1]") + frame(b'{"cmd":"nope"}') + frame(b'{"cmd":7}') + frame(b'{"nocmd":1}'))


# --- CSV of sim/fit (fuzz_sim_fit_csv.cpp) and identify's experiments (fuzz_identify_csv.cpp) ----------------
def shared_ident_rows(n):
    f = root.parent / "shared" / "data" / "aeroshield_ident.csv"
    if not f.exists():
        return None
    return "".join(f.read_text().splitlines(keepends=True)[: n + 1])


def csv_seeds():
    reset("fuzz_sim_fit_csv")
    reset("fuzz_identify_csv")
    ident = shared_ident_rows(60)
    if ident:
        write("fuzz_sim_fit_csv", "aeroshield-ident-60-rows.csv", ident)
        write("fuzz_identify_csv", "aeroshield-ident-60-rows.csv", ident)
    steps = "u_vrms,y_rad\n" + "".join(f"{1.5 if k >= 5 else 0.0},{0.01 * k}\n" for k in range(20))
    write("fuzz_sim_fit_csv", "steps.csv", steps)
    write("fuzz_sim_fit_csv", "crlf-comments-blank.csv", "# a comment\r\nu_vrms,y_rad,other\r\n\r\n1.0,0.0,x\r\n2.0,0.1,y\r\n")
    write("fuzz_identify_csv", "states-and-outputs.csv", "u_vrms,theta_rad,theta_dot\n" + "".join(f"1.0,{0.01 * k},0.1\n" for k in range(15)))
    write("fuzz_identify_csv", "furuta.csv", "v_cmd,theta_rad,alpha_rad\n" + "".join(f"0.5,{0.001 * k},{0.002 * k}\n" for k in range(15)))


# --- text-line telemetry: [mode] device bytes (fuzz_text_telemetry.cpp) --------------------------------------
def text_telemetry():
    reset("fuzz_text_telemetry")
    balboa = "Starting\r\n" + "".join(f"{0.01 * k:.2f}\t{0.02 * k:.2f}\t0.10\t-0.10\t0.00\r\n" for k in range(8))
    write("fuzz_text_telemetry", "balboa-text", bytes([(3 << 2) | 0]) + balboa.encode())
    write("fuzz_text_telemetry", "balboa-text-bad-lines", bytes([0]) + b"0.01\t0.02\r\nnan\tinf\tovf\t1\t2\r\n0.1\t0.2\t0.3\t0.4\t0.5\r\n")
    csv = "boot\r\n" + "".join(f"{k},{0.001 * k:.4f},{k * 0.5:.1f}\n" for k in range(8))
    write("fuzz_text_telemetry", "csv-after-reset", bytes([(7 << 2) | 2 | 1]) + csv.encode())
    write("fuzz_text_telemetry", "csv-bad-lines", bytes([1]) + b"1,2\n3,x,4\n,,\n5,6.0000,7.0,8\n")


# --- RFC 2217: [split seed] then the client's stream (fuzz_rfc2217.cpp) -------------------------------------
IAC, SB, SE, WILL, WONT, DO, DONT = 255, 250, 240, 251, 252, 253, 254
COM = 44


def sub(code, value=b""):
    body = bytes([COM, code]) + value
    return bytes([IAC, SB]) + body.replace(b"\xff", b"\xff\xff") + bytes([IAC, SE])


def rfc2217():
    reset("fuzz_rfc2217")
    # What pyserial's rfc2217:// does on open: options, then the port settings, DTR and RTS, a purge.
    nego = bytes([IAC, WILL, 0, IAC, DO, 0, IAC, WILL, 3, IAC, DO, 3, IAC, WILL, COM])
    settings = (sub(1, struct.pack(">I", 250000)) + sub(2, b"\x08") + sub(3, b"\x01") + sub(4, b"\x01") + sub(5, b"\x01")
                + sub(5, b"\x08") + sub(5, b"\x0b") + sub(12, b"\x03"))
    data = struct.pack("<f", 20.0) + b"\xff\xff\x00\x00" + struct.pack("<f", 40.0)
    write("fuzz_rfc2217", "pyserial-open-and-data", bytes([7]) + nego + settings + data)
    write("fuzz_rfc2217", "raw-data-no-telnet", bytes([1]) + struct.pack("<f", 20.0) * 4)
    write("fuzz_rfc2217", "dtr-toggle-suspend", bytes([3]) + nego + sub(5, b"\x09") + sub(5, b"\x08") + sub(12, b"\x01")
          + sub(8) + data + sub(9) + sub(0) + sub(0, b"client 1.0") + sub(10, b"\xff") + sub(11, b"\x00"))
    write("fuzz_rfc2217", "refusals", bytes([11]) + bytes([IAC, WILL, 1, IAC, DO, 24, IAC, DONT, 0, IAC, WONT, 3])
          + sub(2, b"\x07") + sub(3, b"\x02") + sub(4, b"\x02") + sub(5, b"\x02") + sub(5, b"\x05") + sub(1, b"\0\0\0\0")
          + sub(99) + bytes([IAC, 241, IAC, 243, IAC, 246, IAC, 1, IAC, SB, IAC, SE]) + bytes([IAC, SB, COM]) + b"x" * 80 + bytes([IAC, SE]))
    write("fuzz_rfc2217", "truncated", bytes([0]) + nego + bytes([IAC, SB, COM, 1, 0, 3]))


# --- packet records: rerun (fuzz_rerun_record.cpp) and identify ------------------------------------------------
def records(hilbench):
    scenarios = {
        "aeroshield": {"plant": "aeroshield", "controller": {"type": "pid", "period_s": 0.02, "measurement": "theta_deg",
                                                             "ref": [[0, 20]]},
                       "assert": [{"signal": "theta_deg", "metric": "max_abs", "below": 1000}]},
        "furuta": {"plant": "furuta-seed000", "controller": {"type": "open_loop", "period_s": 0.02, "command": {"control": [[0, 0.5]]}},
                   "assert": [{"signal": "theta_rad", "metric": "max_abs", "below": 1000}]},
        "balboa-text": {"plant": "balboa-seed002-firmware", "controller": {"type": "listen", "period_s": 0.05},
                        "assert": [{"signal": "telemetry_lines", "metric": "final", "near": 0, "tol": 1000}]},
    }
    made = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, body in scenarios.items():
            # A 1 ms boot: a rerun simulates the boot too, and a fuzzer reruns the record thousands of times.
            spec = {"name": "fuzz-seed-" + name, "duration_s": 0.3, "boot_ms": 1, **body}
            file = pathlib.Path(tmp) / (name + ".json")
            file.write_text(json.dumps(spec))
            out = pathlib.Path(tmp) / name
            run = subprocess.run([hilbench, "run", str(file), "--out", str(out), "--no-plot"], capture_output=True, text=True)
            record = out / "record.csv"
            if not record.exists():
                raise SystemExit(f"make_corpus: {name}: no record ({run.stderr.strip()})")
            made[name] = record.read_bytes()
    reset("fuzz_rerun_record")
    for name, data in made.items():
        write("fuzz_rerun_record", name + "-record.csv", data)
    write("fuzz_identify_csv", "aeroshield-record.csv", made["aeroshield"])
    write("fuzz_identify_csv", "furuta-record.csv", made["furuta"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hilbench", help="a hilbench binary to make the packet records with")
    args = parser.parse_args()
    kept = {}
    if not args.hilbench:  # keep the records made last time
        for harness, names in (("fuzz_rerun_record", None), ("fuzz_identify_csv", ("seed-aeroshield-record.csv", "seed-furuta-record.csv"))):
            for f in (corpus / harness).glob("seed-*"):
                if names is None or f.name in names:
                    kept[f] = f.read_bytes()
    serial_rx()
    control()
    http()
    websocket()
    copy_fixtures("fuzz_plant_file", "plants")
    copy_fixtures("fuzz_device_file", "devices")
    copy_fixtures("fuzz_protocol_file", "protocols")
    copy_fixtures("fuzz_scenario_file", "scenarios")
    for f in sorted((fixtures / "scenarios" / "failing").glob("*.json")):
        write("fuzz_scenario_file", "failing-" + f.name, f.read_bytes())
    copy_fixtures("fuzz_lab_file", "labs")
    write("fuzz_lab_file", "tcp-seats.json", json.dumps({"control": "127.0.0.1:0", "defaults": {"plant": "aeroshield"}, "seats": [
        {"name": "a", "tcp": "127.0.0.1:0", "seed": 4}, {"name": "b", "plant": "furuta-seed000", "tcp": "127.0.0.1:0", "record": "b.csv"}]}))
    csv_seeds()
    text_telemetry()
    rfc2217()
    if args.hilbench:
        records(args.hilbench)
    else:
        for f, data in kept.items():
            f.write_bytes(data)


if __name__ == "__main__":
    main()
