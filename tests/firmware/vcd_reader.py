"""A small VCD reader for the tests (no Debian package ships a Python one: `apt-cache search vcd` has
GTKWave and unrelated packages only). It parses what IEEE 1364 §18 allows a writer to emit: nested
$scope, $var of wire/reg/real, #time, scalar (0/1/x/z), vector (b...) and real (r...) changes, $dumpvars.
Strict: a change of an undeclared identifier, a time going backwards or a malformed token raises."""
import bisect


class VcdError(ValueError):
    pass


class Vcd:
    def __init__(self, path):
        self.vars = {}      # "mcu.uart0.tx" -> identifier code
        self.kinds = {}     # code -> ("wire", width) or ("real", 64)
        self.changes = {}   # code -> [(t, value)], value int (None for x/z) or float
        self.end_time = 0
        with open(path) as f:
            self._parse(f.read().split())

    def _parse(self, tokens):
        scope, i, t = [], 0, 0
        definitions = True
        while i < len(tokens):
            tok = tokens[i]
            if definitions:
                if tok == "$scope":
                    scope.append(tokens[i + 2]); i += 4; continue
                if tok == "$upscope":
                    scope.pop(); i += 2; continue
                if tok == "$var":
                    kind, width, code, name = tokens[i + 1], int(tokens[i + 2]), tokens[i + 3], tokens[i + 4]
                    end = tokens.index("$end", i)
                    self.vars[".".join(scope + [name])] = code
                    self.kinds[code] = ("real" if kind == "real" else "wire", width)
                    self.changes[code] = []
                    i = end + 1; continue
                if tok == "$enddefinitions":
                    definitions = False; i += 2; continue
                if tok.startswith("$"):
                    i = tokens.index("$end", i) + 1; continue
                raise VcdError(f"unexpected {tok!r} in the header")
            if tok in ("$dumpvars", "$end", "$dumpall", "$dumpon", "$dumpoff"):
                i += 1; continue
            if tok.startswith("#"):
                nt = int(tok[1:])
                if nt < t:
                    raise VcdError(f"time goes back from {t} to {nt}")
                t = nt; self.end_time = t; i += 1; continue
            if tok[0] in "bBrR":
                code = tokens[i + 1]
                value = float(tok[1:]) if tok[0] in "rR" else (None if any(c in "xXzZ" for c in tok[1:]) else int(tok[1:], 2))
                i += 2
            elif tok[0] in "01xXzZ":
                code = tok[1:]
                value = int(tok[0]) if tok[0] in "01" else None
                i += 1
            else:
                raise VcdError(f"malformed change {tok!r}")
            if code not in self.changes:
                raise VcdError(f"change of undeclared identifier {code!r}")
            self.changes[code].append((t, value))

    def signal(self, name):
        """[(t, value)] of the variable `name` ("scope.sub.var")."""
        if name not in self.vars:
            raise KeyError(f"{name} not in the VCD (has: {', '.join(sorted(self.vars))})")
        return self.changes[self.vars[name]]


def value_at(changes, t, times=None):
    """The value a signal holds at time t (its last change at or before t); `times`: [t for t, _ in changes]."""
    times = times if times is not None else [ct for ct, _ in changes]
    k = bisect.bisect_right(times, t)
    return changes[k - 1][1] if k > 0 else None


def uart_bytes(line, bit_ns):
    """8N1 frames decoded from a UART line's level changes, as a logic analyser does: a falling edge from
    idle is a start bit, each data bit sampled in the middle of its bit time. [(start_t, byte)]."""
    out = []
    edges = list(line)
    times = [t for t, _ in edges]
    busy_until = -1
    for t, v in edges:
        if v == 0 and t >= busy_until:
            byte = 0
            for k in range(8):
                level = value_at(edges, t + (1.5 + k) * bit_ns, times)
                byte |= (level & 1) << k
            if value_at(edges, t + 9.5 * bit_ns, times) != 1:
                raise VcdError(f"framing error at {t} ns: no stop bit")
            out.append((t, byte))
            busy_until = t + 9.5 * bit_ns
    return out


def i2c_conditions(sda, scl):
    """START and STOP conditions from SDA/SCL: SDA falling (START) or rising (STOP) while SCL is high."""
    events = sorted([(t, "sda", v) for t, v in sda] + [(t, "scl", v) for t, v in scl], key=lambda e: e[0])
    level = {"sda": 1, "scl": 1}
    out = []
    for t, line, v in events:
        if line == "sda" and level["scl"] == 1 and v != level["sda"]:
            out.append((t, "start" if v == 0 else "stop"))
        level[line] = v
    return out
