#!/usr/bin/env bash
# Frames per second and samples per pixel per second of `snell view` (under Xvfb when no display exists) for the
# Teapot and Cuboctahedron analogues at 256x256 and 512x512 (issue 5). Time to 1% relative RMSE comes from the
# Vulkan sweeps of `snell bench` at the same sizes (see docs/benchmarks.md).
# Usage: tests/bench/viewer_fps.sh [SNELL_BINARY] [FRAMES]   (a benchmark, not a test: ~2 min)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
snell="${1:-$root/build/release/app/snell}"
frames="${2:-120}"
run=()
if [[ -z ${DISPLAY:-} ]]; then run=(xvfb-run -a -s "-screen 0 1024x768x24"); fi
echo "| scene | window | frames | fps | spp reached | spp/s |"
echo "|---|---|---|---|---|---|"
for scene in cuboctahedron teapot; do
    for size in 256x256 512x512; do
        line=$("${run[@]}" "$snell" view "$root/assets/$scene.glb" --size "$size" --frames "$frames" 2>&1 |
               grep -E "^snell view: [0-9]+ frames in" || true)
        if [[ -z $line ]]; then echo "| $scene | $size | failed | | | |"; continue; fi
        python3 - "$line" "$scene" "$size" <<'PY'
import re, sys
line, scene, size = sys.argv[1:]
m = re.search(r"(\d+) frames in ([\d.]+) s \(([\d.]+) fps\), (\d+) spp", line)
f, t, fps, spp = int(m[1]), float(m[2]), float(m[3]), int(m[4])
print(f"| {scene} | {size} | {f} | {fps:.1f} | {spp} | {spp/t:.1f} |")
PY
    done
done
