#!/usr/bin/env bash
# Issue 10's tail check: the share of an image's variance carried by its 10 noisiest pixel-channels, from the
# renderer's per-pixel variance of the mean (`--variance`), at the command-line defaults. Usage:
# noisiest_channels.sh SIZE SPP SCENE... (BACKEND=vulkan for the Vulkan backend). Needs python3 with numpy.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
snell="$root/build/release/app/snell"
size="$1"; spp="$2"; shift 2
out="$(mktemp -d)"
printf "| scene | estimator | share of the variance in the 10 noisiest pixel-channels | relative noise (per pixel, RMS) |\n|---|---|---|---|\n"
for sc in "$@"; do
    "$snell" render "$root/assets/$sc.glb" --backend "${BACKEND:-cpu}" --spp "$spp" --size "${size}x${size}" --seed 1 \
        --out "$out/m.pfm" --variance "$out/v.pfm" --stats "$out/s.json" --quiet
    python3 - "$sc" "$out" <<'PY'
import json, sys, numpy as np
def pfm(p):
    with open(p, 'rb') as f:
        f.readline(); w, h = map(int, f.readline().split()); s = float(f.readline())
        return np.frombuffer(f.read(), dtype='<f4' if s < 0 else '>f4').astype(np.float64)
sc, out = sys.argv[1], sys.argv[2]
m, v = pfm(out + '/m.pfm'), pfm(out + '/v.pfm')
top = np.sort(v)[::-1][:10].sum() / max(v.sum(), 1e-300)
est = json.load(open(out + '/s.json'))['volume_estimator']
print(f"| {sc} | {est} | {100 * top:.2f}% | {100 * np.sqrt(v.mean()) / m.mean():.2f}% |")
PY
done
