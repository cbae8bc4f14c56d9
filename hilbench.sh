#!/usr/bin/env bash
# The two Quick-start commands (README):
#   ./hilbench.sh demo   the main job: build if needed, then run it
#   ./hilbench.sh test   build if needed, then run the whole test suite (also under ASan+UBSan)
# and ./hilbench.sh build, which only builds, and ./hilbench.sh fuzz [SECONDS [HARNESS...]], which runs the
# libFuzzer harnesses (tests/fuzz) for SECONDS each (default 60) and prints a table. Each installs missing
# Debian packages first (idempotent: no apt call when everything is present; as root directly, otherwise
# through sudo).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"

build_packages=(cmake make g++ lld pkg-config libeigen3-dev libboost-dev libsundials-dev nlohmann-json3-dev libgtest-dev)
# clang, its compiler-rt (libclang_rt.fuzzer, ASan, UBSan) and its OpenMP runtime (SUNDIALS' CMake package
# asks for OpenMP, which under clang is libomp) build the sanitizer tree. GTKWave and Xvfb are not
# installed: only tests/firmware/gtkwave_screenshot.sh (a docs script, no test) uses them.
fuzz_packages=(clang libclang-rt-14-dev libomp-14-dev)
test_packages=(python3 python3-serial python3-matplotlib python3-venv python3-setuptools python3-wheel dpkg-dev socat octave octave-instrument-control gnuplot-nox libsimavr-dev gcc-avr avr-libc arduino-core-avr gdb-avr chromium "${fuzz_packages[@]}")
demo_packages=(python3 python3-serial python3-matplotlib)
# The sanitizer tree (the test job's second pass, and the fuzzers): clang, ASan+UBSan, libFuzzer's coverage
# on every object and the harnesses built (HILBENCH_FUZZ); the normal tree stays GCC.
sanitizer_tree=build-asan
sanitizer_options=(-DHILBENCH_SANITIZE=ON -DHILBENCH_BENCHMARKS=OFF -DCMAKE_CXX_COMPILER=clang++ -DHILBENCH_FUZZ=ON)
jobs="$(nproc 2>/dev/null || echo 2)"

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

# The browser tests install playwright-core with npm. Node.js may come from elsewhere (nodesource ships npm
# inside its nodejs): only when there is no npm at all are Debian's nodejs and npm installed.
ensure_npm() {
  command -v npm >/dev/null 2>&1 || ensure_packages nodejs npm
}

ensure_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "hilbench.sh: installing ${missing[*]}" >&2
  as_root apt-get update -qq
  # Without recommends: they add 160 packages here (a Java runtime, Octave's manual, Qt's gnuplot, printing)
  # that nothing of ours uses, and a third of the install time.
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# timed PHASE COMMAND...: runs it and says how long it took (the CI log's per-phase breakdown).
timed() {
  local phase="$1" start=$SECONDS
  shift
  "$@"
  echo "hilbench.sh: $phase took $((SECONDS - start)) s" >&2
}

# configure DIR [-DKEY=VALUE...]: once per build tree; again when its cache holds another value for one of
# the options (a tree made before the sanitizer tree was clang's): with another compiler from a fresh
# cache, since the compiler cannot change in an existing one (other cached settings are then lost).
configure() {
  local dir="$1"
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON "$@" >/dev/null
    return
  fi
  local option key value cached compiler_changed=0 changed=0
  for option in "$@"; do
    key="${option#-D}" value="${option#*=}"
    key="${key%%=*}"
    cached="$(sed -n "s/^$key:[A-Z]*=//p" "$dir/CMakeCache.txt")"
    if [ "$key" = CMAKE_CXX_COMPILER ]; then
      [ "$(readlink -f "$(command -v "$value" || echo "$value")")" = "$(readlink -f "$cached")" ] || compiler_changed=1
    elif [ "$cached" != "$value" ]; then
      changed=1
    fi
  done
  if [ "$compiler_changed" -eq 1 ]; then
    echo "hilbench.sh: $dir was configured with another compiler; configuring it afresh ($*)" >&2
    cmake --fresh -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON "$@" >/dev/null
  elif [ "$changed" -eq 1 ]; then
    cmake -S . -B "$dir" "$@" >/dev/null
  fi
}

# configure_and_build DIR [cmake options...]: configures once, then builds everything incrementally.
configure_and_build() {
  configure "$@"
  cmake --build "$1" -j "$jobs"
}

case "${1:-}" in
  build)
    ensure_packages "${build_packages[@]}"
    configure_and_build build
    ;;
  demo)
    # The main job: an emulated AeroShield on a pty, and the Python PID example steering its pendulum through
    # reference steps in real time (about 20 s). Extra arguments go to the example (see its --help).
    ensure_packages "${build_packages[@]}" "${demo_packages[@]}"
    configure build
    cmake --build build -j "$jobs" --target hilbench >/dev/null  # the server only: no need to wait for the tests
    shift
    demo_tmp="$(mktemp -d "${TMPDIR:-/tmp}/hilbench-demo.XXXXXX")"
    demo_out="$here/build/demo"
    mkdir -p "$demo_out"
    server_pid=""
    # Stops the server (SIGTERM: a background job of a script ignores SIGINT) and waits for it, whatever
    # ended the demo: success, a failed loop, Ctrl-C.
    demo_stop_server() {
      [ -n "$server_pid" ] || return 0
      kill -TERM "$server_pid" 2>/dev/null || true
      local waited=0
      while kill -0 "$server_pid" 2>/dev/null && [ "$waited" -lt 100 ]; do sleep 0.1; waited=$((waited + 1)); done
      kill -0 "$server_pid" 2>/dev/null && kill -KILL "$server_pid" 2>/dev/null
      wait "$server_pid" 2>/dev/null || server_status=$?
      server_pid=""
    }
    server_status=0
    trap 'demo_stop_server; rm -rf "$demo_tmp"' EXIT
    trap 'echo "hilbench.sh: interrupted" >&2; exit 130' INT TERM
    ./build/hilbench serve --link "$demo_tmp/aeroshield.tty" >"$demo_tmp/serve.out" 2>"$demo_tmp/serve.err" &
    server_pid=$!
    for _ in $(seq 100); do
      grep -q '^ready ' "$demo_tmp/serve.out" && break
      kill -0 "$server_pid" 2>/dev/null || break
      sleep 0.1
    done
    if ! grep -q '^ready ' "$demo_tmp/serve.out"; then
      echo "hilbench.sh: hilbench serve did not get ready:" >&2
      cat "$demo_tmp/serve.err" >&2
      exit 1
    fi
    echo "hilbench serve: $(grep '^ready ' "$demo_tmp/serve.out")"
    echo "The emulated AeroShield runs in real time on that pty; the Python PID example now opens it like the"
    echo "real board's port and lifts the pendulum with the propeller (o = pendulum angle, | = reference):"
    echo
    demo_status=0
    /usr/bin/python3 clients/python/examples/pid.py "$demo_tmp/aeroshield.tty" --out "$demo_out/pid" "$@" ||
      demo_status=$?
    demo_stop_server
    stopped="$(grep '^stopped ' "$demo_tmp/serve.out" || true)"
    if [ "$server_status" -ne 0 ] || [ -z "$stopped" ]; then
      echo "hilbench.sh: hilbench serve did not stop cleanly (exit $server_status):" >&2
      cat "$demo_tmp/serve.err" >&2
      [ "$demo_status" -ne 0 ] || demo_status=1
    else
      commands="$(grep -o '"commands":[0-9]*' <<<"$stopped" | cut -d: -f2 || true)"
      framing="$(grep -o '"framing_suspect":[0-9]*' <<<"$stopped" | cut -d: -f2 || true)"
      echo "hilbench serve stopped cleanly: ${commands:-?} commands answered, ${framing:-?} framing errors"
    fi
    exit "$demo_status"
    ;;
  test)
    # Every test in the normal build; then, under AddressSanitizer + UndefinedBehaviorSanitizer in a tree of
    # its own, every C++ (GoogleTest) test and the AVR firmware tests (their Python drivers are thin; the time
    # goes to `hilbench firmware`, whose simavr runner no GoogleTest covers). The other script tests (Python
    # client, Octave, the browser) spend their time in their own interpreters and run once, in the first pass.
    timed "package check" ensure_packages "${build_packages[@]}" "${test_packages[@]}"
    timed "npm check" ensure_npm
    timed "normal build" configure_and_build build
    timed "normal tests" ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600
    # The sanitizer tree is clang's, with the fuzz harnesses: their CTest entries (Fuzz.*, label cpp) replay
    # the checked-in corpus and fuzz a few seconds each in this pass.
    timed "sanitizer build" configure_and_build "$sanitizer_tree" "${sanitizer_options[@]}"
    timed "sanitizer tests" env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$sanitizer_tree" --output-on-failure -j "$jobs" --timeout 900 -L 'cpp|firmware' -LE octave
    ;;
  fuzz)
    # Every harness (or those named) SECONDS each, one after another, on the corpus it has grown so far
    # (build-asan/fuzz/NAME/corpus, seeded from tests/fuzz/corpus/NAME); findings are saved under
    # build-asan/fuzz/NAME/findings/ and named in the table. Exit 1 on any crash, timeout or leak.
    seconds="${2:-60}"
    case "$seconds" in '' | *[!0-9]*) echo "usage: ./hilbench.sh fuzz [SECONDS [HARNESS...]]" >&2; exit 2 ;; esac
    shift $(( $# < 2 ? $# : 2 ))
    ensure_packages "${build_packages[@]}" "${fuzz_packages[@]}"
    configure "$sanitizer_tree" "${sanitizer_options[@]}"
    timed "fuzz build" cmake --build "$sanitizer_tree" -j "$jobs" --target hilbench_fuzzers >/dev/null
    list="$sanitizer_tree/tests/fuzz/harnesses.txt"
    results=()
    failed=0
    while read -r name exe corpus dict; do
      if [ $# -gt 0 ] && [[ " $* " != *" $name "* ]]; then continue; fi
      echo "hilbench.sh: fuzzing $name for $seconds s" >&2
      out="$(tests/fuzz/run_harness.sh "$exe" "$corpus" "$dict" "$sanitizer_tree/fuzz/$name" "$seconds")" || failed=1
      results+=("${out%%$'\n'*}")
      [[ "$out" == *$'\n'* ]] && echo "${out#*$'\n'}" >&2  # a finding's report
    done <"$list"
    [ ${#results[@]} -gt 0 ] || { echo "hilbench.sh: no harness named $* (see $list)" >&2; exit 2; }
    field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<"$2"; }
    echo
    echo "libFuzzer, $seconds s per harness, seed ${HILBENCH_FUZZ_SEED:-1}, $(date -u +%Y-%m-%d) ($(nproc) cores):"
    printf '%-20s %12s %9s %9s %8s %9s %6s\n' harness executions exec/s "cov (ft)" crashes timeouts leaks
    for line in "${results[@]}"; do
      read -r _ name _ <<<"$line"
      printf '%-20s %12s %9s %9s %8s %9s %6s\n' "$name" "$(field execs "$line")" "$(field exec_per_s "$line")" \
        "$(field ft "$line")" "$(field crashes "$line")" "$(field timeouts "$line")" "$(field leaks "$line")"
    done
    for line in "${results[@]}"; do
      for f in $(grep -o 'finding=[^ ]*' <<<"$line" | cut -d= -f2); do echo "finding: $f (log: $(dirname "$(dirname "$f")")/log)"; done
    done
    exit "$failed"
    ;;
  *)
    echo "usage: ./hilbench.sh demo|test|build|fuzz [SECONDS [HARNESS...]]" >&2
    exit 2
    ;;
esac
