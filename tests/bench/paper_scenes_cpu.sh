#!/usr/bin/env bash
# Times the CPU reference (`walter`) on the seven W09 scene analogues at the paper's settings (512², 64 spp; 128 for
# the bumpy sphere) and prints a markdown table next to the paper's 8-core times, plus the culling funnel.
# Usage: tests/bench/paper_scenes_cpu.sh [SNELL_BINARY] [OUT_DIR]   (a benchmark, not a test: it takes ~30+ min)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
snell="${1:-$root/build/release/app/snell}"
out="${2:-$root/build/bench-paper-cpu}"
mkdir -p "$out"
declare -A paper=([teapot]=15.3 [cuboctahedron]=13.9 [amber]=19.2 [glass_tile]=66.9 [glass_mosaic]=87.8 [pool]=59.4 [bumpy_sphere]=304.3)
echo "| scene | spp | time here (2 cores) | paper (8-core Core2) | ratio here/paper | receivers/s | nodes/receiver | triangles tested/receiver | solved/receiver | roots/receiver |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for scene in teapot cuboctahedron amber glass_tile glass_mosaic pool bumpy_sphere; do
    spp=64
    [[ $scene == bumpy_sphere ]] && spp=128
    "$snell" render "$root/assets/$scene.glb" --backend cpu --spp $spp --size 512x512 --out "$out/$scene.exr" \
        --preview "$out/$scene.png" --stats "$out/$scene.json" --quiet
    python3 - "$out/$scene.json" "$scene" "$spp" "${paper[$scene]}" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); scene, spp, paper = sys.argv[2], sys.argv[3], float(sys.argv[4])
t = s["time_seconds"]; r = max(1, s["receivers_queried"])
print(f"| {scene} | {spp} | {t:.1f} s | {paper} s | {t/paper:.2f} | {r/t:.3g} | {s['tree_nodes_visited']/r:.0f} | "
      f"{s['triangles_tested']/r:.1f} | {s['triangles_solved']/r:.2f} | {s['roots_per_receiver']:.2f} |")
PY
done
