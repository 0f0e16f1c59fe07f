#!/usr/bin/env bash
# Round 1's estimator against a candidate setting, side by side on the CPU at equal spp: time, relative noise from
# two seeds (RMS(a − b)/√2 over the image mean, no trust in variance outputs), the image means, and the efficiency
# gain (noise_round1/noise_candidate)² · (time_round1/time_candidate): how many times longer round 1 needs for the
# candidate's error. Round 1 is `--volume-estimator sample --sampler independent --split-depth 0` (the baseline
# build's estimator, commit 1e3a373); the candidate's options come from CANDIDATE_ARGS (default: none, i.e. the
# command-line defaults: the auto volume estimator, split depth 1, sobol).
# BACKEND=vulkan compares on the Vulkan backend (the same defaults). Usage: volume_estimators.sh [SIZE] [SPP]
# [SCENES...]. Needs python3 with numpy (`pip install numpy`; for this
# script's arithmetic only, not a dependency of snell).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
snell="$root/build/release/app/snell"
backend="${BACKEND:-cpu}"
size="${1:-48}"; spp="${2:-16}"; shift 2 || true
scenes=("$@")
[[ ${#scenes[@]} -gt 0 ]] || scenes=(cuboctahedron teapot amber glass_tile glass_mosaic pool bumpy_sphere sphere_1280)
read -r -a candidate <<< "${CANDIDATE_ARGS:-}"
out="$(mktemp -d)"
echo "backend $backend; candidate: its defaults ${candidate[*]:+plus ${candidate[*]}}"
echo
printf "| scene | round-1 s | round-1 noise | candidate s | candidate noise | mean ratio c/r | efficiency gain | quadrature err |\n|---|---|---|---|---|---|---|---|\n"
for sc in "${scenes[@]}"; do
    for run in round1 candidate; do
        extra=(--volume-estimator sample --sampler independent --split-depth 0)
        [[ $run == candidate ]] && extra=("${candidate[@]}")
        [[ $run == candidate && ${#candidate[@]} -eq 0 ]] && extra=(--quiet)
        for seed in 1 2; do
            "$snell" render "$root/assets/$sc.glb" --backend "$backend" --spp "$spp" --size "${size}x${size}" --seed "$seed" \
                "${extra[@]}" --out "$out/${run}_$seed.pfm" --stats "$out/${run}_$seed.json" --quiet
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
for e in ('round1', 'candidate'):
    a, b = pfm(f'{d}/{e}_1.pfm'), pfm(f'{d}/{e}_2.pfm')
    j = [json.load(open(f'{d}/{e}_{s}.json')) for s in (1, 2)]
    m = 0.5 * (a.mean() + b.mean())
    r[e] = dict(t=0.5 * (j[0]['time_seconds'] + j[1]['time_seconds']), n=np.sqrt(((a - b) ** 2).mean() / 2) / m, m=m,
                q=j[0]['quadrature_relative_error'])
s, i = r['round1'], r['candidate']
gain = (s['n'] / i['n']) ** 2 * (s['t'] / i['t'])
print(f"| {sc} | {s['t']:.2f} | {100*s['n']:.1f}% | {i['t']:.2f} | {100*i['n']:.1f}% | {i['m']/s['m']:.4f} | {gain:.2f}x | {i['q']:.2g} |")
PY
done
rm -rf "$out"
