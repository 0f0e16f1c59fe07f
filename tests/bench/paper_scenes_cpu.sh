#!/usr/bin/env bash
# Times the CPU reference (`walter`) on the seven W09 scene analogues at the paper's settings (512², 64 spp; 128 for
# the bumpy sphere) and prints a markdown table next to the paper's 8-core times, plus the culling funnel.
# Usage: tests/bench/paper_scenes_cpu.sh [SNELL_BINARY] [OUT_DIR]   (a benchmark, not a test: ~25 min on 2 cores)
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

# The paper's component ablation on Pool (no hierarchy: 32x slower; guaranteed oracle: 2.4x), plus each culling test
# off. Run at 128x128, 4 spp: the ratio, not the absolute time, is the result, and no-tree at full size takes hours.
echo
echo "| Pool ablation (128x128, 4 spp) | time | ratio to full method | paper ratio |"
echo "|---|---|---|---|"
base=""
for variant in "full:" "no hierarchy:--no-tree" "guaranteed oracle:--oracle guaranteed" \
               "no sidedness cull:--no-cull-sidedness" "no critical-angle cull:--no-cull-critical" \
               "no spindle cull:--no-cull-spindle" "no half-vector cone cull:--no-cull-hcone"; do
    name="${variant%%:*}"; flags="${variant#*:}"
    # shellcheck disable=SC2086  # flags is a word list by design
    "$snell" render "$root/assets/pool.glb" --backend cpu --spp 4 --size 128x128 --out "$out/pool_ablation.exr" \
        --stats "$out/pool_ablation.json" --quiet $flags
    t=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["time_seconds"])' "$out/pool_ablation.json")
    [[ -z $base ]] && base=$t
    paper_ratio="-"
    [[ $name == "no hierarchy" ]] && paper_ratio="32"
    [[ $name == "guaranteed oracle" ]] && paper_ratio="2.4"
    python3 -c 'import sys; n,t,b,p=sys.argv[1:]; print(f"| {n} | {float(t):.2f} s | {float(t)/float(b):.2f} | {p} |")' \
        "$name" "$t" "$base" "$paper_ratio"
done
