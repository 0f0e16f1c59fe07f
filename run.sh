#!/usr/bin/env bash
# The main job: builds the release preset and renders the default scene. With a display (and the viewer built)
# it opens `snell view`; without one it writes snell.png (and snell.exr) in the current folder.
set -euo pipefail
root="$(cd "$(dirname "$0")" && pwd)"
scene="${1:-$root/assets/cuboctahedron.glb}"
cmake --preset release -S "$root" > /dev/null
cmake --build --preset release -j "$(nproc)"
snell="$root/build/release/app/snell"
if [[ -n "${DISPLAY:-}" ]] && "$snell" view --help > /dev/null 2>&1 && "$snell" view --check-display > /dev/null 2>&1; then
    exec "$snell" view "$scene"
fi
"$snell" render "$scene" --backend cpu --spp 64 --out snell.exr --preview snell.png
echo "wrote $(pwd)/snell.png and $(pwd)/snell.exr"
