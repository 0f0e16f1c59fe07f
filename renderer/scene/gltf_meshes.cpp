// Meshes and primitives: every primitive's references checked, TRIANGLES primitives placed in the world and
// grouped into medium boundaries (per node and material) and opaque triangles, then flattened into the scene.
#include "core/math.h"
#include "scene/gltf_convert.h"

#include <cmath>
#include <glm/gtc/matrix_inverse.hpp>

namespace snell::gltf_detail {

namespace {

/// A primitive's data, read and checked: positions, normals (empty when it has none) and triangle indices.
struct PrimitiveData {
    std::vector<glm::dvec3> pos, nrm;
    std::vector<uint32_t> indices;
};

/// Reads one TRIANGLES primitive; false (with a warning) for one that is skipped.
bool read_primitive(Context& ctx, const tinygltf::Model& m, const tinygltf::Primitive& prim, const std::string& who,
                    PrimitiveData& out) {
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES) {
        ctx.warn(who + ": mode " + std::to_string(mode) + " is not TRIANGLES; skipped");
        return false;
    }
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
        ctx.warn(who + ": no POSITION attribute; skipped");
        return false;
    }
    if (prim.material >= int(m.materials.size()) || prim.material < -1)
        ctx.error(who, "material " + std::to_string(prim.material) + " does not exist");
    if (!prim.targets.empty()) ctx.warn_once("morph", "morph targets are ignored (base geometry is used)");

    std::vector<glm::dvec3> pos = read_vec3(ctx, m, pos_it->second, who + ".attributes.POSITION");
    std::vector<glm::dvec3> nrm;
    auto nrm_it = prim.attributes.find("NORMAL");
    if (nrm_it != prim.attributes.end()) {
        nrm = read_vec3(ctx, m, nrm_it->second, who + ".attributes.NORMAL");
        if (nrm.size() != pos.size()) ctx.error(who, "NORMAL and POSITION have different counts");
    }
    for (const auto& [semantic, accessor] : prim.attributes) {
        if (accessor < 0 || size_t(accessor) >= m.accessors.size())
            ctx.error(who + ".attributes." + semantic, "accessor " + std::to_string(accessor) + " does not exist");
        if (m.accessors[size_t(accessor)].count != pos.size())
            ctx.error(who + ".attributes." + semantic, "count differs from POSITION's");
    }
    std::vector<uint32_t> indices;
    if (prim.indices >= 0) indices = read_indices(ctx, m, prim.indices, pos.size(), who + ".indices");
    else if (prim.indices < -1) ctx.error(who, "indices accessor is negative");
    else {
        indices.resize(pos.size());
        for (size_t i = 0; i < indices.size(); ++i) indices[i] = uint32_t(i);
    }
    if (indices.size() % 3 != 0)
        ctx.error(who, std::to_string(indices.size()) + " indices is not a multiple of 3 for TRIANGLES");

    out = {std::move(pos), std::move(nrm), std::move(indices)};
    return true;
}

/// The group the primitive's triangles go to (its node's boundary for that material, or the opaque group) and,
/// in `slot`, its material's scene slot; parses the material the first time it is used.
GeometryBuilder::Group* primitive_group(Context& ctx, const tinygltf::Model& m, GeometryBuilder& geo, size_t node,
                                        size_t mesh_index, const tinygltf::Primitive& prim,
                                        std::map<int, uint32_t>& material_slot, std::map<int, ParsedMaterial>& parsed,
                                        uint32_t& slot) {
    if (!parsed.count(prim.material))
        parsed[prim.material] = parse_material(ctx, m, prim.material);  // default material
    const ParsedMaterial& pm = parsed[prim.material];
    if (!material_slot.count(prim.material)) {
        material_slot[prim.material] = uint32_t(ctx.scene->materials.size());
        ctx.scene->materials.push_back(pm.material);
    }
    slot = material_slot[prim.material];

    GeometryBuilder::Group* group = &geo.opaque;
    if (pm.material.kind == SurfaceKind::boundary) {
        auto key = std::make_pair(node, prim.material);
        auto it = geo.boundary_index.find(key);
        if (it == geo.boundary_index.end()) {
            it = geo.boundary_index.emplace(key, geo.boundaries.size()).first;
            geo.boundaries.emplace_back();
            auto& g = geo.boundaries.back();
            g.name = named("nodes", node, m.nodes[node].name) + " " + idx("meshes", mesh_index);
            g.medium = pm.medium;
            g.medium.name = pm.material.name;
            g.material = slot;
        }
        group = &geo.boundaries[it->second];
    }
    return group;
}

/// Transforms the primitive into the world and appends its non-degenerate triangles to `group`.
void emit_triangles(Context& ctx, GeometryBuilder& geo, GeometryBuilder::Group* group, uint32_t slot,
                    const glm::dmat4& world, const PrimitiveData& data, const std::string& who) {
    const std::vector<glm::dvec3>& pos = data.pos;
    const std::vector<glm::dvec3>& nrm = data.nrm;
    const std::vector<uint32_t>& indices = data.indices;
    // World transform; normals by the inverse transpose; mirroring (det < 0) flips the winding so that
    // counter-clockwise still means "seen from the side the normal points to".
    glm::dmat3 linear(world);
    glm::dmat3 normal_matrix = glm::inverseTranspose(linear);
    bool mirrored = glm::determinant(linear) < 0;
    std::vector<glm::vec3> wp(pos.size());
    for (size_t i = 0; i < pos.size(); ++i) wp[i] = glm::vec3(glm::dvec3(world * glm::dvec4(pos[i], 1.0)));
    for (const glm::vec3& p : wp)
        if (!all_finite(p)) ctx.error(who, "a transformed position is not finite");
    if (ctx.scene->triangles.size() + geo.opaque.triangles.size() + indices.size() / 3 > ctx.limits.max_triangles)
        ctx.error(who, "scene exceeds the triangle cap");

    // Vertices are emitted per primitive; a file without NORMAL gets one vertex per triangle corner so that
    // each triangle's vertex normals equal its facet normal (flat).
    const bool has_normals = !nrm.empty();
    std::vector<uint32_t> remap(pos.size(), UINT32_MAX);
    std::vector<bool> normal_ok(pos.size(), true);
    std::vector<glm::vec3> wn(pos.size());
    if (has_normals)
        for (size_t i = 0; i < pos.size(); ++i) {
            glm::dvec3 n = normal_matrix * nrm[i];
            double len = glm::length(n);
            normal_ok[i] = len > 1e-20 && std::isfinite(len);
            if (!normal_ok[i]) ++geo.invalid_normals;
            wn[i] = normal_ok[i] ? glm::vec3(n / len) : glm::vec3(0.0f);
        }
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        uint32_t i0 = indices[t], i1 = indices[t + 1], i2 = indices[t + 2];
        if (mirrored) std::swap(i1, i2);
        glm::dvec3 p0(wp[i0]), p1(wp[i1]), p2(wp[i2]);
        glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
        glm::dvec3 cr = glm::cross(e1, e2);
        double area2 = glm::length(cr);
        // Zero-area (or float-rounded to near zero) triangles: relative test of method.md §1.6 (ε_area, f64).
        if (!(area2 > 1e-12 * (glm::dot(e1, e1) + glm::dot(e2, e2)))) {
            ++geo.degenerate;
            continue;
        }
        glm::vec3 ng = glm::vec3(cr / area2);
        uint32_t corner[3] = {i0, i1, i2};
        glm::uvec3 tri;
        if (has_normals && normal_ok[i0] && normal_ok[i1] && normal_ok[i2]) {
            if (glm::dot(glm::dvec3(ng), glm::dvec3(wn[i0] + wn[i1] + wn[i2])) < 0) ++geo.flipped_normals;
            for (int k = 0; k < 3; ++k) {
                uint32_t v = corner[k];
                if (remap[v] == UINT32_MAX) {
                    remap[v] = uint32_t(group->positions.size());
                    group->positions.push_back(wp[v]);
                    group->normals.push_back(wn[v]);
                }
                tri[k] = remap[v];
            }
        } else {
            for (int k = 0; k < 3; ++k) {
                tri[k] = uint32_t(group->positions.size());
                group->positions.push_back(wp[corner[k]]);
                // A zero or NaN vertex normal falls back to the geometric normal (scene-format.md).
                group->normals.push_back(has_normals && normal_ok[corner[k]] ? wn[corner[k]] : ng);
            }
        }
        group->triangles.push_back(tri);
        if (group == &geo.opaque) geo.opaque_material.push_back(slot);
    }
}

}  // namespace

/// References and formats of every primitive of a mesh, whether or not a node instances it.
void check_mesh(const Context& ctx, const tinygltf::Model& m, size_t mesh_index) {
    const tinygltf::Mesh& mesh = m.meshes[mesh_index];
    if (mesh.primitives.empty()) ctx.error(named("meshes", mesh_index, mesh.name), "has no primitives");
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = mesh.primitives[p];
        std::string who = named("meshes", mesh_index, mesh.name) + ".primitives[" + std::to_string(p) + "]";
        if (prim.material < -1 || prim.material >= int(m.materials.size()))
            ctx.error(who, "material " + std::to_string(prim.material) + " does not exist");
        size_t count = 0;
        for (const auto& [semantic, accessor] : prim.attributes) {
            std::string aw = who + ".attributes." + semantic;
            if (accessor < 0 || size_t(accessor) >= m.accessors.size())
                ctx.error(aw, "accessor " + std::to_string(accessor) + " does not exist");
            const tinygltf::Accessor& acc = m.accessors[size_t(accessor)];
            if ((semantic == "POSITION" || semantic == "NORMAL") &&
                (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT))
                ctx.error(aw, "accessors[" + std::to_string(accessor) + "] must be VEC3 of FLOAT");
            if (count && acc.count != count) ctx.error(aw, "count differs from the primitive's other attributes");
            count = acc.count;
        }
        for (const auto& target : prim.targets)
            for (const auto& [semantic, accessor] : target)
                if (accessor < 0 || size_t(accessor) >= m.accessors.size())
                    ctx.error(who + ".targets." + semantic, "accessor " + std::to_string(accessor) + " does not exist");
        auto pos = prim.attributes.find("POSITION");
        if (prim.indices >= 0 && pos != prim.attributes.end())
            (void)read_indices(ctx, m, prim.indices, m.accessors[size_t(pos->second)].count, who + ".indices");
        else if (prim.indices < -1 || prim.indices >= int(m.accessors.size()))
            ctx.error(who, "indices accessor " + std::to_string(prim.indices) + " does not exist");
    }
}

void add_primitive(Context& ctx, const tinygltf::Model& m, GeometryBuilder& geo, size_t node, size_t mesh_index,
                   size_t prim_index, const glm::dmat4& world, std::map<int, uint32_t>& material_slot,
                   std::map<int, ParsedMaterial>& parsed) {
    const tinygltf::Primitive& prim = m.meshes[mesh_index].primitives[prim_index];
    std::string who =
        named("meshes", mesh_index, m.meshes[mesh_index].name) + ".primitives[" + std::to_string(prim_index) + "]";
    PrimitiveData data;
    if (!read_primitive(ctx, m, prim, who, data)) return;
    uint32_t slot = 0;
    GeometryBuilder::Group* group = primitive_group(ctx, m, geo, node, mesh_index, prim, material_slot, parsed, slot);
    emit_triangles(ctx, geo, group, slot, world, data, who);
}

void flatten_geometry(Context& ctx, const GeometryBuilder& geo) {
    Scene& scene = *ctx.scene;
    // Flatten: boundaries first (one medium each), then opaque triangles.
    for (size_t b = 0; b < geo.boundaries.size(); ++b) {
        auto& g = geo.boundaries[b];
        if (g.triangles.empty()) continue;
        Boundary bd;
        bd.name = g.name;
        bd.first_triangle = uint32_t(scene.triangles.size());
        bd.triangle_count = uint32_t(g.triangles.size());
        bd.medium = uint32_t(scene.media.size());
        uint32_t base = uint32_t(scene.positions.size());
        scene.positions.insert(scene.positions.end(), g.positions.begin(), g.positions.end());
        scene.normals.insert(scene.normals.end(), g.normals.begin(), g.normals.end());
        for (const glm::uvec3& t : g.triangles) {
            scene.triangles.push_back(t + base);
            scene.triangle_material.push_back(g.material);
            scene.triangle_medium.push_back(bd.medium);
        }
        scene.media.push_back(g.medium);
        scene.boundaries.push_back(bd);
    }
    {
        uint32_t base = uint32_t(scene.positions.size());
        scene.positions.insert(scene.positions.end(), geo.opaque.positions.begin(), geo.opaque.positions.end());
        scene.normals.insert(scene.normals.end(), geo.opaque.normals.begin(), geo.opaque.normals.end());
        for (size_t t = 0; t < geo.opaque.triangles.size(); ++t) {
            scene.triangles.push_back(geo.opaque.triangles[t] + base);
            scene.triangle_material.push_back(geo.opaque_material[t]);
            scene.triangle_medium.push_back(k_no_medium);  // filled by validate_scene
        }
    }
    if (geo.degenerate) ctx.warn("dropped " + std::to_string(geo.degenerate) + " degenerate (zero-area) triangles");
    if (geo.invalid_normals)
        ctx.warn(std::to_string(geo.invalid_normals) + " zero or NaN vertex normals replaced by geometric normals");
    if (geo.flipped_normals)
        ctx.warn(std::to_string(geo.flipped_normals) + " triangles whose vertex normals point against their winding");
}

}  // namespace snell::gltf_detail
