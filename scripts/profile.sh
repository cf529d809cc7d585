#!/usr/bin/env bash
# Instruction-count profile and heap profile of the planning cycle over the benchmark corpus.
#
#   scripts/profile.sh [BUILD_DIR] [callgrind|heap|both] [-- asvp_profile_cycle options]
#
# BUILD_DIR (default build/h-perf) must have been configured with -DASVP_BUILD_BENCHMARKS=ON;
# the script builds asvp_profile_cycle there. Results go to BUILD_DIR/profile/:
#  - callgrind.out + callgrind.txt: callgrind restricted to asvp::bench::profiled_passes (the
#    planning passes, not the corpus construction), with the inclusive cost per function. The
#    "Ir per cycle" line divides the total by the number of cycles: use it for before / after
#    comparisons on a shared machine (wall-clock times are noisy there, instruction counts not).
#  - dhat.out + heap.txt: valgrind DHAT over the whole run; heap.txt lists the allocation
#    sites with their counts (the planning loop should contribute none after its first cycle;
#    tests/alloc checks that with a counting allocator).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build/h-perf}"
mode="${2:-callgrind}"
shift $(( $# >= 2 ? 2 : $# ))
if [[ "${1:-}" == "--" ]]; then shift; fi
extra=("$@")
if [[ ${#extra[@]} -eq 0 ]]; then extra=(--groups closed-loop --minutes 0.5 --passes 1); fi

cmake --build "$build" --target asvp_profile_cycle >/dev/null
exe="$build/bench/asvp_profile_cycle"
out="$build/profile"
mkdir -p "$out"

if [[ "$mode" == callgrind || "$mode" == both ]]; then
  valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.out" \
    --toggle-collect='asvp::bench::profiled_passes*' "$exe" "${extra[@]}" | tee "$out/run.txt"
  callgrind_annotate --inclusive=yes "$out/callgrind.out" 2>/dev/null | head -60 > "$out/callgrind.txt"
  total=$(grep -m1 -E '^[0-9,]+ +\(100' "$out/callgrind.txt" | awk '{gsub(",", "", $1); print $1}')
  cycles=$(grep -m1 -oE '[0-9]+ cycles' "$out/run.txt" | awk '{print $1}')
  echo "Ir total $total over $cycles cycles: Ir per cycle $(( total / cycles ))" | tee -a "$out/callgrind.txt"
  echo "callgrind: $out/callgrind.txt"
fi
if [[ "$mode" == heap || "$mode" == both ]]; then
  valgrind --tool=dhat --dhat-out-file="$out/dhat.out" "$exe" "${extra[@]}" 2>"$out/heap.txt" >/dev/null
  grep -E 'Total:|At t-gmax|At t-end' "$out/heap.txt" || true
  echo "dhat: $out/dhat.out (view with dh_view.html), summary $out/heap.txt"
fi
