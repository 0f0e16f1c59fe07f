#!/bin/bash
# Query CPU time of solver::find_connections, a baseline build's snell_solver_bench against this build's, on the same
# receivers (uniform inside each boundary, seed 7), runs alternating ROUNDS times (default 5), the fastest of each kept
# (thread CPU time: the shared machine disturbs it less than wall time), and whether the roots are the same.
# Usage: solver_ab.sh BASELINE_SOLVER_BENCH SCENE...   (a baseline: any build of tests/bench/solver_bench.cpp)
root="$(cd "$(dirname "$0")/../.." && pwd)"
base="$1"; shift
now="$root/build/release/tests/snell_solver_bench" R="${ROUNDS:-5}" T="${TMPDIR:-/tmp}/solver_ab.$$"
mkdir -p "$T"
echo "| scene | baseline us/query | this build us/query | ratio | roots (baseline) | missed | extra |"
echo "|---|---|---|---|---|---|---|"
for sc in "$@"; do
  "$base" "$root/assets/$sc.glb" --receivers 2000 --reps 1 --dump "$T/ref.txt" > /dev/null
  b=1e30 n=1e30
  for r in $(seq "$R"); do
    t=$("$base" "$root/assets/$sc.glb" --receivers 2000 --reps 3 | grep -o '[0-9.]* us/query' | cut -d' ' -f1)
    b=$(python3 -c "print(min($b, $t))")
    t=$("$now" "$root/assets/$sc.glb" --receivers 2000 --reps 3 | grep -o '[0-9.]* us/query' | cut -d' ' -f1)
    n=$(python3 -c "print(min($n, $t))")
  done
  cmp=$("$now" "$root/assets/$sc.glb" --receivers 2000 --reps 1 --compare "$T/ref.txt" | grep '^compare')
  python3 -c "
import re, sys
m = re.search(r'(\d+) reference roots, (\d+) missed, (\d+) extra', '''$cmp''')
print(f'| $sc | {$b:.2f} | {$n:.2f} | {$b / $n:.2f}x | {m.group(1)} | {m.group(2)} | {m.group(3)} |')"
done
rm -rf "$T"
