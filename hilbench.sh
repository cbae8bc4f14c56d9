#!/usr/bin/env bash
# The two Quick-start commands (README):
#   ./hilbench.sh demo   the main job: build if needed, then run it
#   ./hilbench.sh test   build if needed, then run the whole test suite (also under ASan+UBSan)
# and ./hilbench.sh build, which only builds. Each installs missing Debian packages first (idempotent:
# no apt call when everything is present; as root directly, otherwise through sudo).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"

build_packages=(cmake make g++ pkg-config libeigen3-dev libboost-dev libsundials-dev nlohmann-json3-dev libgtest-dev)
test_packages=(python3 python3-serial socat)
jobs="$(nproc 2>/dev/null || echo 2)"

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

ensure_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "hilbench.sh: installing ${missing[*]}" >&2
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
}

# configure_and_build DIR [cmake options...]: configures once, then builds incrementally.
configure_and_build() {
  local dir="$1"
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON "$@" >/dev/null
  fi
  cmake --build "$dir" -j "$jobs"
}

case "${1:-}" in
  build)
    ensure_packages "${build_packages[@]}"
    configure_and_build build
    ;;
  demo)
    ensure_packages "${build_packages[@]}"
    configure_and_build build >/dev/null
    shift
    exec ./build/hilbench fit --min-fit 80 "$@"
    ;;
  test)
    ensure_packages "${build_packages[@]}" "${test_packages[@]}"
    configure_and_build build
    ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600
    # The same suite under AddressSanitizer + UndefinedBehaviorSanitizer, in its own build tree.
    configure_and_build build-asan -DHILBENCH_SANITIZE=ON
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 900
    ;;
  *)
    echo "usage: ./hilbench.sh demo|test|build" >&2
    exit 2
    ;;
esac
