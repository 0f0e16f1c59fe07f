// Converts a parsed tinygltf model into the flat Scene: the checks of every element, then the node graph walked
// with its transforms, lights and the camera. Accessors, extension values, materials and meshes have files of
// their own (gltf_convert.h). Every rejection names the glTF element.
#include "core/math.h"
#include "scene/gltf_convert.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <tiny_gltf.h>

namespace snell::gltf_detail {

namespace {

// --- nodes ---------------------------------------------------------------------------------------------------

glm::dmat4 local_matrix(Context& ctx, const tinygltf::Node& n, size_t i) {
    std::string who = named("nodes", i, n.name);
    auto finite = [&](const std::vector<double>& v, const char* what) {
        for (double d : v)
            if (!std::isfinite(d)) ctx.error(who, std::string(what) + " is not finite");
    };
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) ctx.error(who, "matrix must have 16 numbers");
        if (!n.translation.empty() || !n.rotation.empty() || !n.scale.empty())
            ctx.error(who, "has both matrix and TRS properties");
        finite(n.matrix, "matrix");
        glm::dmat4 mtx = glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
        if (std::abs(glm::determinant(mtx)) < 1e-300) ctx.error(who, "matrix is singular");
        return mtx;
    }
    glm::dvec3 t(0.0), s(1.0);
    glm::dquat q(1.0, 0.0, 0.0, 0.0);
    if (!n.translation.empty()) {
        if (n.translation.size() != 3) ctx.error(who, "translation must have 3 numbers");
        finite(n.translation, "translation");
        t = {n.translation[0], n.translation[1], n.translation[2]};
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4) ctx.error(who, "rotation must have 4 numbers");
        finite(n.rotation, "rotation");
        q = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF stores x, y, z, w
        double len = glm::length(q);
        if (!(len > 1e-12)) ctx.error(who, "rotation quaternion has zero length");
        if (std::abs(len - 1.0) > 1e-3) ctx.warn(who + ": rotation is not a unit quaternion; normalised");
        q = q / len;
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3) ctx.error(who, "scale must have 3 numbers");
        finite(n.scale, "scale");
        s = {n.scale[0], n.scale[1], n.scale[2]};
        if (s.x == 0 || s.y == 0 || s.z == 0) ctx.error(who, "scale has a zero component (singular transform)");
    }
    glm::dmat4 T = glm::translate(glm::dmat4(1.0), t);
    glm::dmat4 R = glm::mat4_cast(q);
    glm::dmat4 S = glm::scale(glm::dmat4(1.0), s);
    return T * R * S;
}

/// One mesh primitive placed in the world by a node.
struct Instance {
    size_t node;
    glm::dmat4 world;
};

/// Checks references, single parents and acyclicity; returns the scene's root nodes.
std::vector<int> check_graph(Context& ctx, const tinygltf::Model& m) {
    const size_t count = m.nodes.size();
    std::vector<int> parent(count, -1);
    for (size_t i = 0; i < count; ++i) {
        const tinygltf::Node& n = m.nodes[i];
        std::string who = named("nodes", i, n.name);
        for (size_t c = 0; c < n.children.size(); ++c) {
            int child = n.children[c];
            if (child < 0 || size_t(child) >= count)
                ctx.error(who, "children[" + std::to_string(c) + "] refers to missing node " + std::to_string(child));
            if (size_t(child) == i) ctx.error(who, "is its own child (node loop)");
            if (parent[size_t(child)] >= 0)
                ctx.error(idx("nodes", size_t(child)), "has two parents (nodes[" +
                                                           std::to_string(parent[size_t(child)]) + "] and nodes[" +
                                                           std::to_string(i) + "])");
            parent[size_t(child)] = int(i);
        }
        if (n.mesh >= 0 && size_t(n.mesh) >= m.meshes.size())
            ctx.error(who, "mesh " + std::to_string(n.mesh) + " does not exist");
        if (n.mesh < -1) ctx.error(who, "mesh index is negative");
        if (n.camera >= 0 && size_t(n.camera) >= m.cameras.size())
            ctx.error(who, "camera " + std::to_string(n.camera) + " does not exist");
        if (n.skin >= 0 && size_t(n.skin) >= m.skins.size())
            ctx.error(who, "skin " + std::to_string(n.skin) + " does not exist");
    }
    // With single parents, a cycle is a parent chain that never reaches a root.
    for (size_t i = 0; i < count; ++i) {
        size_t steps = 0;
        for (int p = parent[i]; p >= 0; p = parent[size_t(p)])
            if (++steps > count) ctx.error(idx("nodes", i), "is part of a node loop (the node graph must be acyclic)");
    }
    std::vector<int> roots;
    if (m.scenes.empty()) {
        if (m.defaultScene >= 0)
            ctx.error("scene", "default scene " + std::to_string(m.defaultScene) + " does not exist");
        for (size_t i = 0; i < count; ++i)
            if (parent[i] < 0) roots.push_back(int(i));
        if (!roots.empty()) ctx.warn("no scenes: rendering every root node");
        return roots;
    }
    int s = m.defaultScene;
    if (s >= int(m.scenes.size())) ctx.error("scene", "default scene " + std::to_string(s) + " does not exist");
    if (s < 0) s = 0;
    const tinygltf::Scene& sc = m.scenes[size_t(s)];
    std::vector<bool> seen(count, false);
    for (size_t k = 0; k < sc.nodes.size(); ++k) {
        int r = sc.nodes[k];
        std::string who = idx("scenes", size_t(s)) + ".nodes[" + std::to_string(k) + "]";
        if (r < 0 || size_t(r) >= count) ctx.error(who, "refers to missing node " + std::to_string(r));
        if (parent[size_t(r)] >= 0)
            ctx.error(who, "node " + std::to_string(r) + " is not a root (it is a child of nodes[" +
                               std::to_string(parent[size_t(r)]) + "])");
        if (seen[size_t(r)]) ctx.error(who, "node " + std::to_string(r) + " is listed twice");
        seen[size_t(r)] = true;
        roots.push_back(r);
    }
    return roots;
}

const tinygltf::Value* node_light(const Context& ctx, const tinygltf::Node& n, const std::string& who) {
    const tinygltf::Value* ext = ext_object(n.extensions, "KHR_lights_punctual");
    if (!ext) return nullptr;
    if (!ext->IsObject() || !ext->Has("light") || !ext->Get("light").IsInt())
        ctx.error(who, "KHR_lights_punctual must hold an integer 'light'");
    return &ext->Get("light");
}

void add_light(Context& ctx, const tinygltf::Model& m, int index, const glm::dmat4& world, const std::string& who) {
    if (index < 0 || size_t(index) >= m.lights.size())
        ctx.error(who, "KHR_lights_punctual light " + std::to_string(index) + " does not exist");
    const tinygltf::Light& l = m.lights[size_t(index)];
    std::string lw = named("KHR_lights_punctual.lights", size_t(index), l.name);
    Light light;
    if (l.type == "point") light.type = LightType::point;
    else if (l.type == "directional") light.type = LightType::directional;
    else if (l.type == "spot") light.type = LightType::spot;
    else ctx.error(lw, "type '" + l.type + "' is not one of KHR_lights_punctual's point, directional, spot");
    light.name = l.name.empty() ? lw : l.name;
    glm::dvec3 color(1.0);  // tinygltf 2.7 leaves an absent color empty: apply the [1,1,1] default
    if (!l.color.empty()) {
        if (l.color.size() != 3) ctx.error(lw, "color must have 3 components");
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(l.color[size_t(k)]) || l.color[size_t(k)] < 0)
                ctx.error(lw, "color must be finite and >= 0");
            color[k] = l.color[size_t(k)];
        }
    }
    if (!std::isfinite(l.intensity) || l.intensity < 0) ctx.error(lw, "intensity must be finite and >= 0");
    light.intensity = color * l.intensity;
    if (const tinygltf::Value* sphere = ext_object(l.extensions, "SNELL_light_sphere")) {
        if (light.type != LightType::point)
            ctx.error(lw, "SNELL_light_sphere applies to point lights only, not " + l.type);
        if (!sphere->IsObject()) ctx.error(lw, "SNELL_light_sphere is not an object");
        light.radius = number_field(ctx, *sphere, "radius", lw + " SNELL_light_sphere").value_or(0.0);
        if (light.radius < 0) ctx.error(lw, "SNELL_light_sphere radius must be >= 0");
    }
    light.position = glm::dvec3(world[3]);
    if (light.type != LightType::point) {
        // Directional and spot lights shine along the node's local −Z, a direction (scale does not move it).
        const glm::dvec3 minus_z = -glm::dvec3(world[2]);
        const double len = glm::length(minus_z);
        if (!(len > 0) || !std::isfinite(len))
            ctx.error(who, "the transform of " + lw + " has no -Z direction (zero scale)");
        light.direction = minus_z / len;
    }
    if (light.type == LightType::spot) {
        // The specification: 0 <= innerConeAngle < outerConeAngle <= pi/2.
        const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
        if (!std::isfinite(outer) || !(outer > 0) || !(outer <= 0.5 * k_pi))
            ctx.error(lw, "spot outerConeAngle must lie in (0, pi/2], not " + std::to_string(outer));
        if (!std::isfinite(inner) || !(inner >= 0) || !(inner < outer))
            ctx.error(lw, "spot innerConeAngle must lie in [0, outerConeAngle), not " + std::to_string(inner));
        light.inner_cone = inner, light.outer_cone = outer;
    }
    ctx.scene->lights.push_back(light);
}

bool try_camera(Context& ctx, const tinygltf::Model& m, int index, const glm::dmat4& world, const std::string& who) {
    const tinygltf::Camera& c = m.cameras[size_t(index)];
    std::string cw = named("cameras", size_t(index), c.name);
    if (c.type != "perspective") {
        ctx.warn_once("camera:" + std::to_string(index), cw + ": only perspective cameras are used; skipped");
        return false;
    }
    const auto& p = c.perspective;
    if (!(p.yfov > 0 && p.yfov < k_pi)) ctx.error(cw, "yfov must lie in (0, pi)");
    if (!(p.znear > 0) || !std::isfinite(p.znear)) ctx.error(cw, "znear must be > 0");
    if (!(p.aspectRatio >= 0) || !std::isfinite(p.aspectRatio)) ctx.error(cw, "aspectRatio must be > 0");
    Camera& cam = ctx.scene->camera;
    glm::dmat3 r(world);
    cam.position = glm::dvec3(world[3]);
    cam.forward = safe_normalize(r * glm::dvec3(0, 0, -1), glm::dvec3(0));
    glm::dvec3 up = r * glm::dvec3(0, 1, 0);
    up -= glm::dot(up, cam.forward) * cam.forward;
    cam.up = safe_normalize(up, glm::dvec3(0));
    if (glm::length(cam.forward) == 0 || glm::length(cam.up) == 0) ctx.error(who, "camera transform is degenerate");
    cam.yfov = p.yfov;
    cam.aspect = p.aspectRatio > 0 ? p.aspectRatio : 1.0;
    cam.znear = p.znear;
    ctx.scene->camera_from_file = true;
    return true;
}

}  // namespace

void convert_model(Context& ctx, const tinygltf::Model& m) {
    Scene& scene = *ctx.scene;
    for (size_t a = 0; a < m.accessors.size(); ++a) check_accessor_structure(ctx, m, a);
    for (size_t v = 0; v < m.bufferViews.size(); ++v) checked_view(ctx, m, int(v), idx("bufferViews", v));
    check_required_extensions(ctx, m);

    // Data of every accessor (finite floats, sparse indices), used or not: a broken file is broken.
    for (size_t a = 0; a < m.accessors.size(); ++a) (void)read_accessor(ctx, m, a);
    check_textures(ctx, m);
    std::map<int, ParsedMaterial> parsed;
    for (size_t i = 0; i < m.materials.size(); ++i) parsed[int(i)] = parse_material(ctx, m, int(i));
    for (size_t i = 0; i < m.meshes.size(); ++i) check_mesh(ctx, m, i);

    std::vector<int> roots = check_graph(ctx, m);

    GeometryBuilder geo;
    std::map<int, uint32_t> material_slot;
    bool have_camera = false;
    // Depth-first, pre-order, in the order the scene lists its nodes (this defines "the first camera").
    std::vector<std::pair<int, glm::dmat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::dmat4(1.0));
    while (!stack.empty()) {
        auto [ni, parent_world] = stack.back();
        stack.pop_back();
        const tinygltf::Node& n = m.nodes[size_t(ni)];
        std::string who = named("nodes", size_t(ni), n.name);
        glm::dmat4 world = parent_world * local_matrix(ctx, n, size_t(ni));
        if (n.skin >= 0) ctx.warn_once("skin", "skins are ignored (meshes use the node transform)");
        if (n.mesh >= 0)
            for (size_t p = 0; p < m.meshes[size_t(n.mesh)].primitives.size(); ++p)
                add_primitive(ctx, m, geo, size_t(ni), size_t(n.mesh), p, world, material_slot, parsed);
        if (const tinygltf::Value* light = node_light(ctx, n, who)) add_light(ctx, m, light->Get<int>(), world, who);
        if (n.camera >= 0 && !have_camera) have_camera = try_camera(ctx, m, n.camera, world, who);
        for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.emplace_back(*c, world);
    }

    flatten_geometry(ctx, geo);
    if (!have_camera) scene.camera_from_file = false;
}

}  // namespace snell::gltf_detail
