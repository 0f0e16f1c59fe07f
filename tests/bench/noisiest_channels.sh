#!/usr/bin/env bash
# Issue 10's tail check: the share of an image's variance carried by its 10 noisiest pixel-channels, at the
# command-line defaults, measured two ways. Usage: noisiest_channels.sh SIZE SPP SCENE... (BACKEND=vulkan for the
# Vulkan backend, SEEDS=K renders per scene, default 4). Needs python3 with numpy.
#
# - "seeds": each channel's variance from the spread of K renders with seeds 1..K (K − 1 degrees of freedom), the
#   error the images really have (docs/convergence.md: no trust in variance outputs). Biased upwards: the 10 largest
#   of ~7 000 noisy estimates are picked partly for their noise, so a spike-free image also reads a few percent.
# - "variance image": the renderer's per-pixel variance of the mean (`--variance`, sample variance / N) of seed 1.
#   With Sobol samples it overstates the error where stratification works (on the bumpy sphere at 64 spp its total
#   was 15× the seeds' spread, most of it at the silhouette, whose pixels it ranks first), so its ranking is not the
#   error's.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
snell="$root/build/release/app/snell"
size="$1"; spp="$2"; shift 2
seeds="${SEEDS:-4}"
if ! [[ "$seeds" =~ ^[0-9]+$ ]] || (( seeds < 2 )); then echo "noisiest_channels.sh: SEEDS must be 2 or more" >&2; exit 2; fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
printf "| scene | estimator | share of the 10 noisiest, %s seeds | share of the 10 noisiest, variance image | relative noise per pixel, seeds | relative noise per pixel, variance image |\n|---|---|---|---|---|---|\n" "$seeds"
for sc in "$@"; do
    for ((s = 1; s <= seeds; ++s)); do
        extra=()
        (( s == 1 )) && extra=(--variance "$out/v.pfm" --stats "$out/s.json")
        "$snell" render "$root/assets/$sc.glb" --backend "${BACKEND:-cpu}" --spp "$spp" --size "${size}x${size}" \
            --seed "$s" --out "$out/m$s.pfm" --quiet "${extra[@]}"
    done
    python3 - "$sc" "$out" "$seeds" <<'PY'
import json, sys, numpy as np
def pfm(p):
    with open(p, 'rb') as f:
        f.readline(); w, h = map(int, f.readline().split()); s = float(f.readline())
        return np.frombuffer(f.read(), dtype='<f4' if s < 0 else '>f4').astype(np.float64)
sc, out, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
m = np.array([pfm(f'{out}/m{s}.pfm') for s in range(1, k + 1)])
spread = m.var(axis=0, ddof=1)
v = pfm(out + '/v.pfm')
def share(x): return np.sort(x)[::-1][:10].sum() / max(x.sum(), 1e-300)
mean = m.mean()
est = json.load(open(out + '/s.json'))['volume_estimator']
print(f"| {sc} | {est} | {100 * share(spread):.1f}% | {100 * share(v):.1f}% | "
      f"{100 * np.sqrt(spread.mean()) / mean:.2f}% | {100 * np.sqrt(v.mean()) / m[0].mean():.2f}% |")
PY
done
