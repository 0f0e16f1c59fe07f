#!/usr/bin/env bash
# Installs every Debian 12 package snell needs to build, test, fuzz and run; idempotent.
#
# It checks each package with dpkg-query against what is installed now and runs `apt-get update` and
# `apt-get install` only when something is missing, so a second run costs a second. The list is checked
# against the base image's package list (see README), not against whatever a developer installed by hand.
set -euo pipefail

packages=(
    # toolchain
    build-essential g++ cmake ninja-build pkg-config git python3
    # Vulkan: headers + loader, lavapipe (software device), validation layers, vulkaninfo, shader compilers
    libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslang-tools glslc spirv-tools
    # libraries (headers and shared libraries)
    libglfw3-dev libglm-dev libembree-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libtinyexr-dev
    libimgui-dev libgtest-dev libbenchmark-dev
    # display and screenshots for the viewer tests
    xvfb xauth imagemagick
    # sanitizers and libFuzzer: the asan and tsan presets build with clang; libclang-rt-14-dev holds the ASan, UBSan,
    # TSan and libFuzzer runtimes
    clang libclang-rt-14-dev
    # formatting: tests/style/format.sh (run by tests/ci.sh) checks the C++ against .clang-format with version 14
    clang-format
)

missing=()
for p in "${packages[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
    echo "setup: all ${#packages[@]} packages already installed"
    exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "setup: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
    sudo_cmd=(sudo)
fi
echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
echo "setup: done"
