// Loads a snell scene from glTF 2.0 (.gltf + .bin, or .glb) and enforces every rule of scene-format.md.
//
// Any violation throws snell::Error with one line "<file>: <element>: <what is wrong>"; nothing partial is
// returned. Warnings (skipped primitives, ignored light types, dropped degenerate triangles) go to
// Scene::warnings. External files are read only from inside the scene's own folder. A file with no light gets the
// default light (default_light.h) unless LoadOptions says otherwise.
#pragma once

#include "scene/scene.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace snell {

/// Resource caps, so that a hostile file cannot exhaust memory.
struct LoadLimits {
    size_t max_file_bytes = size_t(1) << 30;    ///< the .gltf/.glb itself and each external buffer
    size_t max_image_pixels = size_t(1) << 26;  ///< per decoded texture (64 Mpixel)
    size_t max_triangles = size_t(1) << 26;     ///< whole scene after instancing
};

/// What the loader adds to what the file says.
struct LoadOptions {
    bool default_light = true;  ///< a file with no light gets the camera-relative key light of default_light.h
};

/// Loads and validates the scene at `path`.
Scene load_scene(const std::string& path, const LoadLimits& limits = {}, const LoadOptions& options = {});

/// Loads from memory (for the fuzzer and tests). `name` is used in messages; `binary` selects GLB parsing;
/// `base_dir` is the folder external URIs resolve in; empty means every external URI is refused.
Scene load_scene_from_memory(const uint8_t* data, size_t size, const std::string& name, bool binary,
                             const std::string& base_dir = "", const LoadLimits& limits = {},
                             const LoadOptions& options = {});

}  // namespace snell
