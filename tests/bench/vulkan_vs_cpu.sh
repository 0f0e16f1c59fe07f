#!/usr/bin/env bash
# Samples per second of the Vulkan renderer (lavapipe here, or a GPU) next to the CPU reference on the same scenes and
# settings, measured in one run, and their ratio (issue 4 aims at >= 1/3 of the CPU reference on lavapipe).
# Usage: tests/bench/vulkan_vs_cpu.sh [SNELL_BINARY] [OUT_DIR] [SIZE] [SPP]   (a benchmark, not a test: ~5 min on 2 cores)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
snell="${1:-$root/build/release/app/snell}"
out="${2:-$root/build/bench-vulkan-vs-cpu}"
size="${3:-128x128}"
spp="${4:-32}"
mkdir -p "$out"
echo "| scene | size, spp | cpu samples/s | vulkan samples/s | vulkan / cpu | vulkan device | budget stops |"
echo "|---|---|---|---|---|---|---|"
for scene in teapot cuboctahedron amber glass_tile glass_mosaic pool bumpy_sphere; do
    for backend in cpu vulkan; do
        "$snell" render "$root/assets/$scene.glb" --backend $backend --spp "$spp" --size "$size" \
            --out "$out/${scene}_$backend.exr" --stats "$out/${scene}_$backend.json" --quiet
    done
    python3 - "$out/${scene}_cpu.json" "$out/${scene}_vulkan.json" "$scene" "$size" "$spp" <<'PY'
import json, sys
c, v = (json.load(open(p)) for p in sys.argv[1:3])
scene, size, spp = sys.argv[3:]
rc, rv = c["samples_per_second"], v["samples_per_second"]
print(f"| {scene} | {size}, {spp} | {rc:.3g} | {rv:.3g} | {rv/rc:.2f} | {v['device']} | {v['gpu_loop_budget_hits']} |")
PY
done
