#!/usr/bin/env bash
# walter's volume estimators side by side on the CPU at equal spp: time, relative noise from two seeds
# (RMS(a − b)/√2 over the image mean, no trust in variance outputs), image means, and the efficiency gain of
# integrate over sample, (noise_s/noise_i)² · (time_s/time_i). Usage: volume_estimators.sh [SIZE] [SPP] [SCENES...]
# `sample` runs as round 1 did (no other option); INTEGRATE_ARGS (default "--anchors 4 --split-depth 1") are
# passed to the integrate runs.
# Needs python3 with numpy (not a dependency of snell: `pip install numpy` for this script only).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
snell="$root/build/release/app/snell"
size="${1:-48}"; spp="${2:-16}"; shift 2 || true
scenes=("$@")
[[ ${#scenes[@]} -gt 0 ]] || scenes=(cuboctahedron teapot amber glass_tile glass_mosaic pool bumpy_sphere sphere_1280)
out="$(mktemp -d)"
printf "| scene | sample s | sample noise | integrate s | integrate noise | mean ratio i/s | efficiency gain | quadrature err |\n|---|---|---|---|---|---|---|---|\n"
for sc in "${scenes[@]}"; do
    for est in sample integrate; do
        for seed in 1 2; do
            extra=()
            [[ $est == integrate ]] && read -r -a extra <<< "${INTEGRATE_ARGS---anchors 4 --split-depth 1}"
            "$snell" render "$root/assets/$sc.glb" --backend cpu --spp "$spp" --size "${size}x${size}" --seed "$seed" \
                --volume-estimator "$est" "${extra[@]}" --out "$out/${est}_$seed.pfm" --stats "$out/${est}_$seed.json" --quiet
        done
    done
    python3 - "$out" "$sc" <<'PY'
import json, sys, numpy as np
d, sc = sys.argv[1], sys.argv[2]
def pfm(p):
    with open(p, 'rb') as f:
        f.readline(); w, h = map(int, f.readline().split()); s = float(f.readline())
        return np.frombuffer(f.read(), dtype='<f4' if s < 0 else '>f4').astype(np.float64)
r = {}
for e in ('sample', 'integrate'):
    a, b = pfm(f'{d}/{e}_1.pfm'), pfm(f'{d}/{e}_2.pfm')
    j = [json.load(open(f'{d}/{e}_{s}.json')) for s in (1, 2)]
    m = 0.5 * (a.mean() + b.mean())
    r[e] = dict(t=0.5 * (j[0]['time_seconds'] + j[1]['time_seconds']), n=np.sqrt(((a - b) ** 2).mean() / 2) / m, m=m,
                q=j[0]['quadrature_relative_error'])
s, i = r['sample'], r['integrate']
gain = (s['n'] / i['n']) ** 2 * (s['t'] / i['t'])
print(f"| {sc} | {s['t']:.2f} | {100*s['n']:.1f}% | {i['t']:.2f} | {100*i['n']:.1f}% | {i['m']/s['m']:.4f} | {gain:.2f}x | {i['q']:.2g} |")
PY
done
rm -rf "$out"
