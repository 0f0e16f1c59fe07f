#!/usr/bin/env bash
# The whole test suite, exactly as CI runs it (after ./setup.sh): the C++ formatting check (first, so that a
# formatting slip fails in seconds), the release build with every test layer, then
# under ASan + UBSan (clang) the unit and robustness layers (the bounded libFuzzer runs, the parity and GPU renderer
# tests under the validation layer) and reduced solver and render layers, then the multi-threaded CPU renderer
# under ThreadSanitizer. Each stage prints its wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
# Every test that needs Vulkan fails, not skips, when it cannot get a device or build its pipelines: CI runs on
# lavapipe (./setup.sh installs it), so a missing device there is a broken machine or a broken renderer.
export SNELL_REQUIRE_VULKAN=1
start=$SECONDS
stage() { echo "== [$((SECONDS - start)) s] $*"; }

stage "formatting: every tracked C++ file clang-formatted (fix: tests/style/format.sh --fix)"
tests/style/format.sh --check

stage "release build and full suite"
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

stage "asan build: unit, robustness and reduced solver/render layers under ASan + UBSan, fuzzers for \${SNELL_FUZZ_SECONDS:-60} s each"
cmake --preset asan -DSNELL_FUZZ_SECONDS="${SNELL_FUZZ_SECONDS:-60}"
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"

stage "tsan build: the multi-threaded CPU renderer under ThreadSanitizer"
cmake --preset tsan
cmake --build --preset tsan -j "$jobs"
ctest --preset tsan -j "$jobs"

stage "done"
