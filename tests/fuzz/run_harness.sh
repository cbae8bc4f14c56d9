#!/usr/bin/env bash
# Runs one libFuzzer harness over its checked-in corpus, then fuzzes it for SECONDS, and prints one line:
#   fuzz NAME execs=N exec_per_s=N ft=N crashes=N timeouts=N leaks=N [finding=FILE ...]
# Exit 0 when nothing was found, 1 on any crash, timeout, leak or out-of-memory (each saved input named).
#
#   run_harness.sh [--fresh] EXECUTABLE CORPUS DICT|- WORK SECONDS
#
# WORK holds the run's own corpus (new inputs libFuzzer found: the checked-in CORPUS is only read), the
# saved findings (WORK/findings/crash-SHA1, timeout-..., leak-..., oom-...) and the log (WORK/log).
# --fresh empties WORK's corpus first (the CTest entries: each run starts from the checked-in corpus only,
# so its time does not grow with earlier runs); without it the corpus carries over (`hilbench.sh fuzz`).
# HILBENCH_FUZZ_SEED (default 1) seeds libFuzzer; HILBENCH_FUZZ_TIMEOUT (default 25) is the seconds one
# input may take before it counts as a timeout (a hang: the slowest seed runs in well under a second).
set -euo pipefail

fresh=0
if [ "${1:-}" = "--fresh" ]; then
  fresh=1
  shift
fi
if [ $# -ne 5 ]; then
  echo "usage: run_harness.sh [--fresh] EXECUTABLE CORPUS DICT|- WORK SECONDS" >&2
  exit 2
fi
exe="$1" corpus="$2" dict="$3" work="$4" seconds="$5"
name="$(basename "$exe")"
seed="${HILBENCH_FUZZ_SEED:-1}"
timeout="${HILBENCH_FUZZ_TIMEOUT:-25}"

[ "$fresh" -eq 1 ] && rm -rf "$work/corpus"
mkdir -p "$work/corpus" "$work/findings"
stamp="$work/.started"
: >"$stamp"
log="$work/log"

args=(-seed="$seed" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2560 -print_final_stats=1
      -artifact_prefix="$work/findings/")
[ "$dict" != "-" ] && args+=(-dict="$dict")

# The sanitizers' settings of the test job (abort on the first report, with a stack), unless already set.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

status=0
"$exe" "${args[@]}" "$work/corpus" "$corpus" >"$log" 2>&1 || status=$?

# Figures from libFuzzer's final statistics, else from its last status line ("#N ... ft: F ... exec/s: E").
stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -n 1; }
last_status="$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)"
execs="$(stat number_of_executed_units)"
[ -n "$execs" ] || execs="$(sed -n 's/^#\([0-9]*\).*/\1/p' <<<"$last_status")"
rate="$(stat average_exec_per_sec)"
[ -n "$rate" ] || rate="$(sed -n 's/.*exec\/s: \([0-9]*\).*/\1/p' <<<"$last_status")"
ft="$(grep -oE 'ft: [0-9]+' "$log" | tail -n 1 | cut -d' ' -f2 || true)"

findings=()
while IFS= read -r f; do findings+=("$f"); done < <(find "$work/findings" -type f -newer "$stamp" | sort)
count() { local n=0 f; for f in "${findings[@]}"; do case "$(basename "$f")" in "$1"-*) n=$((n + 1)) ;; esac; done; echo "$n"; }
crashes=$(( $(count crash) + $(count oom) ))
timeouts="$(count timeout)"
leaks="$(count leak)"
if [ "$status" -ne 0 ] && [ ${#findings[@]} -eq 0 ]; then
  crashes=1  # died without saving an input (e.g. in its initialisation): still a failure, the log says why
fi

line="fuzz $name execs=${execs:-0} exec_per_s=${rate:-0} ft=${ft:-0} crashes=$crashes timeouts=$timeouts leaks=$leaks"
for f in "${findings[@]}"; do line+=" finding=$f"; done
echo "$line"
if [ "$crashes" -ne 0 ] || [ "$timeouts" -ne 0 ] || [ "$leaks" -ne 0 ]; then
  # The report itself: the sanitizer's or libFuzzer's, from its first line on (else the log's end).
  echo "--- $name: $log ---"
  first="$(grep -n -m1 -E '^==[0-9]+==|^ALARM|^fuzz finding|^ERROR: libFuzzer|out-of-memory|^terminate called' "$log" | cut -d: -f1 || true)"
  if [ -n "$first" ]; then sed -n "${first},\$p" "$log" | head -n 80; else tail -n 40 "$log"; fi
  exit 1
fi
exit 0
