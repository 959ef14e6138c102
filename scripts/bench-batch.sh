#!/usr/bin/env bash
# Measures `pbd review` of the bundled Chapter 8 demonstration and `pbd batch` throughput over N
# synthesized recordings with 1 and 2 jobs (docs/performance.md "Sessions").
# Usage: scripts/bench-batch.sh [build dir (default build/release)] [N (default 100)]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
n=${2:-100}
pbd="$build/app/pbd"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
now() { date +%s.%N; }
demo="$root/assets/recordings/chapter8_peg_insertion.json"
if [ -f "$demo" ]; then
  mkdir -p ch8 && cp "$demo" ch8/
  t0=$(now); "$pbd" analyze "ch8/$(basename "$demo")" -o ch8/session.json >/dev/null; t1=$(now)
  "$pbd" review ch8/session.json -o ch8/report >/dev/null; t2=$(now)
  printf 'analyze chapter 8: %.2f s wall; review: %.2f s wall\n' "$(echo "$t1 - $t0" | bc)" "$(echo "$t2 - $t1" | bc)"
fi
recs=()
for i in $(seq 1 "$n"); do
  "$pbd" synth "rec$i.json" -n $(( (i % 3) + 1 )) --seed "$i" >/dev/null   # also writes rec$i.truth.json
  recs+=("rec$i.json")
done
for jobs in 1 2; do
  rm -rf "out$jobs"
  t0=$(now)
  "$pbd" batch "${recs[@]}" -o "out$jobs" --jobs "$jobs" 2>/dev/null | tail -1
  t1=$(now)
  s=$(echo "$t1 - $t0" | bc)
  printf 'batch of %d with --jobs %d: %.1f s wall, %.2f sessions/s\n' "$n" "$jobs" "$s" "$(echo "$n / $s" | bc -l)"
done
t0=$(now); "$pbd" batch "${recs[@]}" -o out2 --jobs 2 2>/dev/null | tail -1; t1=$(now)
printf 'resumed batch (all up to date): %.2f s wall\n' "$(echo "$t1 - $t0" | bc)"
