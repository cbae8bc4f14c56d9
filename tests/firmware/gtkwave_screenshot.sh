#!/usr/bin/env bash
# Makes docs/gtkwave.png: the AeroShield MCU sketch under `hilbench firmware --vcd` (lockstep, a host
# sending 60 % for 0.8 s then 0 %), the trace opened in a real GTKWave under Xvfb and grabbed by its own
# File > Grab To File. Usage: tests/firmware/gtkwave_screenshot.sh BUILD_DIR OUT.png
# Needs Debian gtkwave and xvfb (not among the test packages: apt-get install gtkwave xvfb) and python3-serial.
set -euo pipefail
build=$(realpath "$1")
out=$(realpath "$2")
here=$(dirname "$(realpath "$0")")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$build/hilbench" firmware --elf "$build/clients/firmware/aeroshield_mcu.elf" --clock lockstep --ts 0.01 --vcd board.vcd \
  --link ./dev.tty > fw.out 2>&1 &
fw=$!
for _ in $(seq 100); do [ -e dev.tty ] && break; sleep 0.1; done
/usr/bin/python3 - ./dev.tty <<'PY'
import serial, struct, sys
port = serial.Serial(sys.argv[1], 250000, timeout=10)
port.read(22 + 24)                      # banner and boot packet
for u in [60.0] * 80 + [0.0] * 40:      # one command per 10 ms of simulated time
    port.write(struct.pack("<f", u))
    port.read(24)
port.close()
PY
kill -INT "$fw"
wait "$fw"
HILBENCH_GTKWAVE_PNG="$out" timeout 120 xvfb-run -a -s "-screen 0 1600x1000x24" gtkwave --rcvar 'initial_window_x 1500' \
  --rcvar 'initial_window_y 560' --rcvar 'hide_sst 1' -S "$here/gtkwave_view.tcl" board.vcd > gtkwave.log 2>&1
echo "wrote $out"
