#!/usr/bin/env bash
# The whole test suite, exactly as CI runs it (after ./setup.sh): the release build with every test layer, then
# the unit and robustness layers once more under ASan + UBSan (clang), including the bounded libFuzzer runs.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
# Every test that needs Vulkan fails, not skips, when it cannot get a device or build its pipelines: CI runs on
# lavapipe (./setup.sh installs it), so a missing device there is a broken machine or a broken renderer.
export SNELL_REQUIRE_VULKAN=1

echo "== release build and full suite"
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

echo "== asan build: unit and robustness layers under ASan + UBSan, fuzzers for \${SNELL_FUZZ_SECONDS:-60} s each"
cmake --preset asan -DSNELL_FUZZ_SECONDS="${SNELL_FUZZ_SECONDS:-60}"
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"
