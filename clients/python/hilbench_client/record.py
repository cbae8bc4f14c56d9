"""Reading a packet record (`hilbench serve --record FILE.csv`, a scenario's record.csv) in Python.

A record is CSV with one row per telemetry packet, plus lines starting with '#': line 1 is
`# hilbench record {JSON}` (the bench version, plant and its hash, seed, options, clock) and every
`# in {JSON}` line is one input of the emulated MCU (an open, host bytes, a control request), which is
what `hilbench rerun` replays. csv.DictReader would take line 1 for the column names, so use this (or
pandas.read_csv(path, comment='#'), or MATLAB readtable(path, 'CommentStyle', '#')).
"""
import csv
import io
import json

HEADER_PREFIX = "# hilbench record "
INPUT_PREFIX = "# in "


class PacketRecord:
    """header: the first line's JSON (None for a record made before records had one); inputs: the
    journal, in order; rows: one dict per packet (column name -> text, as csv.DictReader gives)."""

    def __init__(self, text):
        self.header = None
        self.inputs = []
        data = []
        for number, line in enumerate(text.splitlines(), start=1):
            if line.startswith(HEADER_PREFIX) and number == 1:
                self.header = json.loads(line[len(HEADER_PREFIX):])
            elif line.startswith(INPUT_PREFIX):
                self.inputs.append(json.loads(line[len(INPUT_PREFIX):]))
            elif not line.startswith("#"):
                data.append(line)
        self.rows = list(csv.DictReader(io.StringIO("\n".join(data) + "\n")))

    def packets(self):
        """The rows of packets that answered a command and reached the host (no boot packets)."""
        return [r for r in self.rows if r["boot"] == "0" and r["delivered"] == "1"]


def read_record(path):
    with open(path, newline="") as f:
        return PacketRecord(f.read())
