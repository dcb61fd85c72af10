#!/usr/bin/env bash
# shallowbox bootstrap: from a fresh Debian 12 machine to a result in one command.
#
#   tools/bootstrap.sh demo   install missing packages, build (Release), run the main job
#   tools/bootstrap.sh test   install missing packages, build, run the whole test suite:
#                             Release tests, the fast tests again under ASan+UBSan, notebooks
#   tools/bootstrap.sh deps   only install missing packages
#
# Environment: SB_BUILD (default build/release), SB_ASAN_BUILD (default build/asan),
# SB_JOBS (default: number of cores), SB_SKIP_ASAN=1 to skip the sanitizer pass.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
mode=${1:-demo}
jobs=${SB_JOBS:-$(nproc)}
build=${SB_BUILD:-build/release}
asan_build=${SB_ASAN_BUILD:-build/asan}

say() { printf '\n== %s\n' "$*"; }

install_deps() {
  local wanted missing=()
  wanted=$(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' tools/setup/debian-packages.txt | awk '{print $1}')
  for p in $wanted; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    say "all $(echo "$wanted" | wc -w) Debian packages present"
    return
  fi
  say "installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  # A fresh machine has no package lists yet; update once, then install.
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

configure_and_build() {  # dir build-type [extra cmake args]
  local dir=$1 type=$2; shift 2
  say "configure + build $dir ($type)"
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$type" "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}

case "$mode" in
  deps)
    install_deps ;;
  demo)
    install_deps
    configure_and_build "$build" Release
    say "main job: shallowbox predict models/S2_A0.062.toml (fixed points, bursts, expected errors)"
    "$build/tools/shallowbox" predict models/S2_A0.062.toml ;;
  test)
    install_deps
    configure_and_build "$build" Release
    say "tests (Release, all but the 'slow' label)"
    ctest --test-dir "$build" -j "$jobs" --output-on-failure -LE slow
    if [ "${SB_SKIP_ASAN:-0}" != 1 ]; then
      configure_and_build "$asan_build" Sanitize -DSHALLOWBOX_BENCHMARKS=OFF  # benchmarks: Release only
      say "fast tests under AddressSanitizer + UndefinedBehaviorSanitizer"
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        LSAN_OPTIONS=suppressions="$here/tests/lsan_suppressions.txt" \
        ctest --test-dir "$asan_build" -j "$jobs" --output-on-failure -L fast
    fi ;;
  *)
    echo "usage: tools/bootstrap.sh demo|test|deps" >&2; exit 2 ;;
esac
