#!/usr/bin/env bash
# Soak test of the planner in the closed loop: `asvp soak` (apps/asvp/soak.cpp) on a release
# build of the asvp tool, plus leak checks (docs/robustness.md).
#
#   scripts/soak.sh [-B dir] [--hours H] [--faults] [--leak] [-- asvp soak arguments...]
#
#   (default)   >= H simulated hours (default 10) of 8-minute runs over seeds and the traffic
#               densities 0.5, 1, 1.5; RSS sampled after every run (growth after warm-up <= 16 MB),
#               watchdog: no planning cycle above 20 ms of thread CPU time, no cycle hanging
#               for 5 s; per-run rows in <dir>/soak.csv. Release build in <dir> (build/soak).
#   --faults    fault-injection mode (sim::FaultInjection): perception noise (0.3 m, 0.3 m/s,
#               0.02 rad), drop-outs of 3 cycles starting with probability 0.03 per agent and
#               cycle, and every third run a 1-minute run with a cut-in appearing 9 m ahead or
#               the leader braking at 6 m/s^2 at t = 20 s (H defaults to 1); rows in
#               <dir>/soak-faults.csv.
#   --leak      leak check: valgrind memcheck on the release build (1 run of 20 s simulated,
#               with faults); with --asan also LeakSanitizer on an AddressSanitizer build in
#               <dir>-asan, or in --asan-dir DIR (e.g. build/sanitize of `cmake --preset
#               sanitize`, whose asvp tool is used as built, without a rebuild), 2 runs of 1 minute;
#               --no-valgrind skips memcheck (and the release build it needs).
#
# Exit status: 0 when every check passed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$here/build/soak"
hours=""
mode=soak
asan=0
asan_dir=""
valgrind=1
extra=()
while (($#)); do
  case "$1" in
    -B) build=$(realpath -m "$2"); shift 2 ;;
    --hours) hours=$2; shift 2 ;;
    --faults) mode=faults; shift ;;
    --leak) mode=leak; shift ;;
    --asan) asan=1; shift ;;
    --asan-dir) asan=1; asan_dir=$(realpath -m "$2"); shift 2 ;;
    --no-valgrind) valgrind=0; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "soak.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done

configure() {  # dir, extra cmake arguments...
  local dir=$1
  shift
  if [[ ! -f "$dir/CMakeCache.txt" ]]; then
    cmake -S "$here" -B "$dir" -G Ninja -DASVP_BUILD_TESTS=OFF -DASVP_BUILD_APPS=ON \
      -DASVP_BUILD_PYTHON=OFF -DASVP_BUILD_BENCHMARKS=OFF "$@" >/dev/null
  fi
  cmake --build "$dir" --target asvp_cli
}

case "$mode" in
  soak)
    configure "$build" -DCMAKE_BUILD_TYPE=Release
    "$build/asvp" soak --hours "${hours:-10}" --minutes 8 --densities 0.5,1,1.5 --csv "$build/soak.csv" "${extra[@]}"
    ;;
  faults)
    configure "$build" -DCMAKE_BUILD_TYPE=Release
    "$build/asvp" soak --hours "${hours:-1}" --minutes 8 --densities 0.5,1,1.5 --first-seed 5000 \
      --faults noise,drop,cutin,brake --csv "$build/soak-faults.csv" "${extra[@]}"
    ;;
  leak)
    status=0
    if ((valgrind == 0)); then
      echo "== valgrind memcheck skipped (--no-valgrind)"
    elif command -v valgrind >/dev/null; then
      configure "$build" -DCMAKE_BUILD_TYPE=Release
      echo "== valgrind memcheck: 1 run of 20 s simulated, with faults"
      valgrind --leak-check=full --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
        --error-exitcode=3 "$build/asvp" soak --hours 0.0055 --minutes 0.3333 --densities 1 \
        --faults noise,drop --max-cycle-ms 100000 --hang-ms 600000 --rss-growth-mb 1000 --warmup-runs 1 \
        "${extra[@]}" || status=1
    else
      echo "soak.sh: valgrind not installed (apt-get install valgrind); memcheck skipped"
      status=1
    fi
    if ((asan)); then
      asan_build=${asan_dir:-$build-asan}
      if [[ -z "$asan_dir" ]]; then
        configure "$asan_build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DASVP_SANITIZE=ON
      elif [[ ! -x "$asan_build/asvp" ]]; then
        echo "soak.sh: no asvp tool in --asan-dir $asan_build (build the asvp_cli target there)" >&2
        exit 2
      fi
      echo "== LeakSanitizer: 2 runs of 1 minute ($asan_build/asvp)"
      ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 "$asan_build/asvp" soak --hours 0.0333 --minutes 1 \
        --densities 1 --max-cycle-ms 1000 --rss-growth-mb 1000 --warmup-runs 1 "${extra[@]}" || status=1
    fi
    exit $status
    ;;
esac
