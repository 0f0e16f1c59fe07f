// Extension objects: numbers and vectors read from a tinygltf::Value with every type checked first (tinygltf 2.7's
// Get() asserts on non-objects), and the extensions a file may require.
#include "scene/gltf_convert.h"

#include <cmath>
#include <set>

namespace snell::gltf_detail {

const tinygltf::Value* ext_object(const tinygltf::ExtensionMap& ext, const char* name) {
    auto it = ext.find(name);
    return it == ext.end() ? nullptr : &it->second;
}

std::optional<double> number_field(const Context& ctx, const tinygltf::Value& obj, const char* key,
                                   const std::string& who) {
    if (!obj.IsObject() || !obj.Has(key)) return std::nullopt;
    const tinygltf::Value& v = obj.Get(key);
    if (!v.IsNumber()) ctx.error(who, std::string(key) + " is not a number");
    double d = v.GetNumberAsDouble();
    if (!std::isfinite(d)) ctx.error(who, std::string(key) + " is not finite");
    return d;
}

std::optional<glm::dvec3> vec3_field(const Context& ctx, const tinygltf::Value& obj, const char* key,
                                     const std::string& who) {
    if (!obj.IsObject() || !obj.Has(key)) return std::nullopt;
    const tinygltf::Value& v = obj.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 3) ctx.error(who, std::string(key) + " must be an array of 3 numbers");
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) {
        const tinygltf::Value& e = v.Get(i);
        if (!e.IsNumber() || !std::isfinite(e.GetNumberAsDouble()))
            ctx.error(who, std::string(key) + "[" + std::to_string(i) + "] is not a finite number");
        out[i] = e.GetNumberAsDouble();
    }
    return out;
}

void check_required_extensions(const Context& ctx, const tinygltf::Model& m) {
    for (const std::string& req : m.extensionsRequired) {
        static const std::set<std::string> supported = {"KHR_materials_ior", "KHR_materials_transmission",
                                                        "KHR_materials_volume", "KHR_materials_volume_scatter",
                                                        "KHR_lights_punctual"};
        if (!supported.count(req)) ctx.error("extensionsRequired", "requires unsupported extension " + req);
    }
}

}  // namespace snell::gltf_detail
