#!/usr/bin/env bash
# The main job: builds the release preset and renders the default scene. With a display it opens `snell view`;
# without one it writes snell.exr and snell.png in the current folder (Vulkan, or the CPU reference if no Vulkan
# device works).
set -euo pipefail
root="$(cd "$(dirname "$0")" && pwd)"
scene="${1:-$root/assets/teapot.glb}"  # the default scene: a good first impression, and fast on lavapipe
cmake --preset release -S "$root" > /dev/null
cmake --build --preset release -j "$(nproc)"
snell="$root/build/release/app/snell"
if "$snell" view --check-display; then
    exec "$snell" view "$scene"
fi
echo "no display: rendering $scene headless"
"$snell" render "$scene" --spp 64 --out snell.exr --preview snell.png ||
    "$snell" render "$scene" --backend cpu --spp 16 --out snell.exr --preview snell.png  # integrate: 16 spp are cleaner than 64 were
echo "wrote $(pwd)/snell.exr and $(pwd)/snell.png"
