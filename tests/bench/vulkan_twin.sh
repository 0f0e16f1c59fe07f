#!/bin/bash
# Issue 10 item 3's bounds, measured: on each scene, the Vulkan twin's image mean against the CPU's (within
# max(0.3%, 3σ)) and its two-seed noise at equal spp against the CPU's (within 20%), both backends with the
# command-line defaults and the same seeds. Usage: vulkan_twin.sh SCENE... (SIZE default 48, SPP default 16,
# SEEDS default "1 2 3 4": an even count, paired (1,2), (3,4), ... for the noise; numpy needed: pip install numpy).
# A benchmark, not a test (tests/render/gpu_render_test.cpp holds the tested bounds): ~20 min for every committed
# scene on 2 cores. The two backends draw the same random numbers for a (pixel, sample, seed)
# (docs/volume_estimator.md "--sampler sobol"), so their images at one seed are correlated: besides σ of the ratio
# as for independent images, the paired σ (from the per-pixel spread over seeds of the Vulkan − CPU difference) is
# reported, far smaller where the twins agree sample by sample; the verdict uses the paired σ, the stricter test.
root="$(cd "$(dirname "$0")/../.." && pwd)"
S="${SNELL:-$root/build/release/app/snell}"; A="$root/assets"
SIZE="${SIZE:-48}"; SPP="${SPP:-16}"; SEEDS="${SEEDS:-1 2 3 4}"
T="$(mktemp -d)"; trap 'rm -rf "$T"' EXIT
echo "| scene | estimator | cpu noise | vulkan noise | noise ratio | mean ratio | σ of ratio | paired σ | within max(0.3%, 3 paired σ) | cpu s | vulkan s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for sc in "$@"; do
  # lavapipe compiles a pipeline at its first dispatch (seconds): warm Mesa's shader cache before timing.
  $S render $A/$sc.glb --backend vulkan --spp 1 --size 8x8 --out $T/w.pfm --quiet
  for seed in $SEEDS; do
    for b in cpu vulkan; do
      $S render $A/$sc.glb --backend $b --spp $SPP --size ${SIZE}x$SIZE --seed $seed --out $T/$b$seed.pfm \
        --stats $T/$b$seed.json --quiet || { echo "| $sc | render failed ($b, seed $seed) |"; continue 3; }
    done
  done
  python3 - $sc $T $SEEDS <<'PY'
import json, sys, numpy as np
def pfm(p):
    with open(p, 'rb') as f:
        f.readline(); w, h = map(int, f.readline().split()); s = float(f.readline())
        return np.frombuffer(f.read(), dtype='<f4' if s < 0 else '>f4').astype(np.float64)
sc, T, seeds = sys.argv[1], sys.argv[2], sys.argv[3:]
r, images = {}, {}
for b in ('cpu', 'vulkan'):
    im = [pfm(f'{T}/{b}{s}.pfm') for s in seeds]
    images[b] = np.array(im)
    m = np.mean([x.mean() for x in im])
    pairs = [(im[i], im[i + 1]) for i in range(0, len(im) - 1, 2)]
    var_px = np.mean([((x - y) ** 2) / 2 for x, y in pairs], axis=0)   # per pixel-channel variance of one render
    noise = np.sqrt(var_px.mean()) / m
    var_mean = var_px.sum() / var_px.size ** 2 / len(im)               # of the mean over all seeds' images
    t = np.mean([json.load(open(f'{T}/{b}{s}.json'))['time_seconds'] for s in seeds])
    est = json.load(open(f'{T}/{b}{seeds[0]}.json')).get('volume_estimator', '?')
    r[b] = (m, noise, var_mean, t, est)
(mc, nc, vc, tc, ec), (mv, nv, vv, tv, ev) = r['cpu'], r['vulkan']
ratio = mv / mc
sigma = ratio * np.sqrt(vc / mc ** 2 + vv / mv ** 2)
diff = images['vulkan'] - images['cpu']                                   # seeds × pixel-channels
sigma_paired = np.sqrt(diff.var(axis=0, ddof=1).sum() / diff.shape[1] ** 2 / diff.shape[0]) / mc
ok = abs(ratio - 1) <= max(0.003, 3 * sigma_paired)
print(f"| {sc} | {ec} | {100*nc:.2f}% | {100*nv:.2f}% | {nv/nc:.2f} | {ratio:.4f} | {sigma:.4f} | {sigma_paired:.5f} | "
      f"{'yes' if ok else '**no**'} | {tc:.2f} | {tv:.2f} |")
PY
done
