// Private to the glTF loader: the conversion context shared by gltf_loader.cpp, the conversion (gltf_model.cpp and
// the files of gltf_convert.h) and scene_validate.cpp.
#pragma once

#include "core/error.h"
#include "scene/gltf_loader.h"
#include "scene/scene.h"

#include <set>
#include <string>

namespace tinygltf {
class Model;
}

namespace snell::gltf_detail {

/// The file being loaded, its limits and where warnings go.
struct Context {
    std::string file;  ///< path or name used in every message
    LoadLimits limits;
    Scene* scene = nullptr;
    std::set<std::string> warned;  ///< one-time warnings already issued

    [[noreturn]] void error(const std::string& element, const std::string& message) const {
        fail(file, element, message);
    }
    void warn(const std::string& message) { scene->warnings.push_back(message); }
    /// Issues `message` only the first time `key` is seen.
    void warn_once(const std::string& key, const std::string& message) {
        if (warned.insert(key).second) warn(message);
    }
};

/// Converts a parsed, structurally valid tinygltf model into the flat scene (gltf_model.cpp).
void convert_model(Context& ctx, const tinygltf::Model& model);

/// The geometric rules on the converted scene: closed outward boundaries, no nesting, lights and camera
/// outside every medium, containment of opaque triangles (scene_validate.cpp).
void validate_scene(Context& ctx);

}  // namespace snell::gltf_detail
