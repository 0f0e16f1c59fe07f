#!/bin/bash
# CPU render time of this build against a baseline build (e.g. commit 1e3a373) at equal spp on the round-1 estimator
# (`--volume-estimator sample --sampler independent --split-depth 0` here, the baseline's only path), the two runs
# alternating REPEATS times per scene; medians, their ratio, whether the two images agree (same seed, same paths: a
# lost or invented root shows as a changed pixel), and the per-receiver funnel of both from --stats.
# Besides the render's own wall time (time_seconds) it records the process's CPU time (user + sys, both threads, the
# scene load included), which a shared machine disturbs far less.
# Usage: solver_speed.sh BASELINE_SNELL SIZE SPP SCENE...   (REPEATS=3 by default; numpy for the arithmetic)
root="$(cd "$(dirname "$0")/../.." && pwd)"
B="$1" size="$2" spp="$3"; shift 3
N="$root/build/release/app/snell" A="$root/assets" R="${REPEATS:-3}" T="${TMPDIR:-/tmp}/solver_speed.$$"
mkdir -p "$T"
for sc in "$@"; do
  for r in $(seq "$R"); do
    TIMEFORMAT="%U %S"
    { time "$B" render "$A/$sc.glb" --backend cpu --spp "$spp" --size "$size" --seed 1 --out "$T/b.pfm" --stats "$T/b$r.json" \
      --quiet; } 2> "$T/b$r.cpu"
    { time "$N" render "$A/$sc.glb" --backend cpu --spp "$spp" --size "$size" --seed 1 --out "$T/n.pfm" --stats "$T/n$r.json" \
      --quiet --volume-estimator sample --sampler independent --split-depth 0; } 2> "$T/n$r.cpu"
  done
  python3 - "$sc" "$T" "$R" <<'PY'
import json, sys, numpy as np
sc, T, R = sys.argv[1], sys.argv[2], int(sys.argv[3])
def pfm(p):
    with open(p, 'rb') as f:
        f.readline(); w, h = map(int, f.readline().split()); s = float(f.readline())
        return np.frombuffer(f.read(), dtype='<f4' if s < 0 else '>f4').astype(np.float64)
runs = {k: [json.load(open(f'{T}/{k}{r}.json')) for r in range(1, R + 1)] for k in 'bn'}
t = {k: sorted(j['time_seconds'] for j in runs[k]) for k in 'bn'}
med = {k: t[k][len(t[k]) // 2] for k in 'bn'}
cpu = {k: sorted(sum(map(float, open(f'{T}/{k}{r}.cpu').read().split()[-2:])) for r in range(1, R + 1)) for k in 'bn'}
cmed = {k: cpu[k][len(cpu[k]) // 2] for k in 'bn'}
a, b = pfm(f'{T}/b.pfm'), pfm(f'{T}/n.pfm')
diff = np.abs(a - b).max() / max(a.mean(), 1e-30)
print(f"{sc}: baseline {med['b']:.2f} s {t['b']}, this build {med['n']:.2f} s {t['n']}, "
      f"speed-up {med['b'] / med['n']:.2f}x; CPU time {cmed['b']:.2f} s against {cmed['n']:.2f} s, "
      f"{cmed['b'] / cmed['n']:.2f}x; images: max |diff| / mean {diff:.1e}")
def funnel(j):
    q = j['receivers_queried']
    f = lambda k: j.get(k, 0) / q
    nc, tc = j['nodes_culled'], j['triangles_culled']
    return (f"nodes {f('tree_nodes_visited'):.1f} (culled: side {nc['sidedness']/q:.1f} crit {nc['critical']/q:.1f} "
            f"spindle {nc['spindle']/q:.1f} hcone {nc['hcone']/q:.1f}), triangles {f('triangles_tested'):.1f} "
            f"(culled: plane {tc['plane_sidedness']/q:.1f} hcone {tc['hcone']/q:.1f} spindle {tc['spindle']/q:.2f} "
            f"crit {tc['critical']/q:.2f}), solved {f('triangles_solved'):.2f} (excluded {f('triangles_excluded'):.2f}), "
            f"GN runs {f('gauss_newton_runs'):.2f} (failed {f('gauss_newton_failures'):.2f}, iterations "
            f"{f('gauss_newton_iterations'):.1f}), subdivisions {f('subdivisions'):.2f}, roots {j['roots_per_receiver']:.3f}")
print(f"  baseline funnel per receiver:   {funnel(runs['b'][0])}")
print(f"  this build funnel per receiver: {funnel(runs['n'][0])}")
PY
done
rm -rf "$T"
