#!/usr/bin/env bash
# The two Quick-start commands (README):
#   ./hilbench.sh demo   the main job: build if needed, then run it
#   ./hilbench.sh test   build if needed, then run the whole test suite (also under ASan+UBSan)
# and ./hilbench.sh build, which only builds. Each installs missing Debian packages first (idempotent:
# no apt call when everything is present; as root directly, otherwise through sudo).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"

build_packages=(cmake make g++ lld pkg-config libeigen3-dev libboost-dev libsundials-dev nlohmann-json3-dev libgtest-dev)
test_packages=(python3 python3-serial python3-matplotlib python3-venv python3-setuptools python3-wheel dpkg-dev socat octave octave-instrument-control gnuplot-nox libsimavr-dev gcc-avr avr-libc arduino-core-avr gdb-avr gtkwave xvfb chromium)
demo_packages=(python3 python3-serial python3-matplotlib)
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

# configure DIR [cmake options...]: once per build tree.
configure() {
  local dir="$1"
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON "$@" >/dev/null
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
    timed "sanitizer build" configure_and_build build-asan -DHILBENCH_SANITIZE=ON -DHILBENCH_BENCHMARKS=OFF
    timed "sanitizer tests" env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 900 -L 'cpp|firmware' -LE octave
    ;;
  *)
    echo "usage: ./hilbench.sh demo|test|build" >&2
    exit 2
    ;;
esac
