// Private to the glTF conversion: what its files by concept share (accessors, extension values, materials,
// meshes); gltf_model.cpp walks the node graph and calls them.
#pragma once

#include "scene/gltf_internal.h"

#include <glm/glm.hpp>
#include <map>
#include <optional>
#include <string>
#include <tiny_gltf.h>
#include <utility>
#include <vector>

namespace snell::gltf_detail {

/// "array[i]": a glTF element in messages.
inline std::string idx(const char* array, size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

/// "array[i] 'name'" (the name only when it has one).
inline std::string named(const char* array, size_t i, const std::string& name) {
    return idx(array, i) + (name.empty() ? "" : " '" + name + "'");
}

// --- accessors and buffer views (gltf_accessors.cpp) ---------------------------------------------------------

/// Checks a buffer view against its buffer; returns the view.
const tinygltf::BufferView& checked_view(const Context& ctx, const tinygltf::Model& m, int view,
                                         const std::string& who);

/// Structural check of one accessor (types, alignment, every range); reads no data.
void check_accessor_structure(const Context& ctx, const tinygltf::Model& m, size_t a);

/// Reads an accessor (already structurally checked) as doubles, applying sparse substitution.
std::vector<double> read_accessor(const Context& ctx, const tinygltf::Model& m, size_t a);

/// Reads a VEC3 FLOAT vertex attribute.
std::vector<glm::dvec3> read_vec3(const Context& ctx, const tinygltf::Model& m, int a, const std::string& who);

/// Reads triangle indices and checks each against the vertex count.
std::vector<uint32_t> read_indices(const Context& ctx, const tinygltf::Model& m, int a, size_t vertex_count,
                                   const std::string& who);

// --- extension objects (gltf_extensions.cpp); tinygltf::Value's Get() asserts on non-objects in tinygltf 2.7 --

/// The extension `name` of an element, or null.
const tinygltf::Value* ext_object(const tinygltf::ExtensionMap& ext, const char* name);

/// The finite number `key` of an extension object, if present (anything else there is an error).
std::optional<double> number_field(const Context& ctx, const tinygltf::Value& obj, const char* key,
                                   const std::string& who);

/// The array of 3 finite numbers `key` of an extension object, if present.
std::optional<glm::dvec3> vec3_field(const Context& ctx, const tinygltf::Value& obj, const char* key,
                                     const std::string& who);

/// Refuses a file that requires an extension snell does not read.
void check_required_extensions(const Context& ctx, const tinygltf::Model& m);

// --- materials and media (gltf_materials.cpp) ----------------------------------------------------------------

/// A material as snell sees it: a medium boundary (with its medium), an opaque Lambertian surface or a thin pane.
struct ParsedMaterial {
    Material material;
    Medium medium;  ///< valid when material.kind == boundary
};

/// Every texture's image and sampler reference resolves.
void check_textures(const Context& ctx, const tinygltf::Model& m);

/// Converts materials[index] (-1: glTF's default material) with its extensions.
ParsedMaterial parse_material(Context& ctx, const tinygltf::Model& m, int index);

// --- meshes and primitives (gltf_meshes.cpp) -----------------------------------------------------------------

/// Accumulates geometry grouped into boundaries (keyed by node and material) and opaque triangles.
struct GeometryBuilder {
    struct Group {
        std::string name;
        Medium medium;
        std::vector<glm::vec3> positions, normals;
        std::vector<glm::uvec3> triangles;
        uint32_t material = 0;
    };
    std::map<std::pair<size_t, int>, size_t> boundary_index;  ///< (node, glTF material) → group
    std::vector<Group> boundaries;
    Group opaque;
    std::vector<uint32_t> opaque_material;
    size_t degenerate = 0;
    size_t flipped_normals = 0;
    size_t invalid_normals = 0;
};

/// References and formats of every primitive of a mesh, whether or not a node instances it.
void check_mesh(const Context& ctx, const tinygltf::Model& m, size_t mesh_index);

/// Adds one primitive of meshes[mesh_index], placed by nodes[node] at `world`, to the geometry; materials are
/// parsed once (`parsed`) and get one scene slot each (`material_slot`).
void add_primitive(Context& ctx, const tinygltf::Model& m, GeometryBuilder& geo, size_t node, size_t mesh_index,
                   size_t prim_index, const glm::dmat4& world, std::map<int, uint32_t>& material_slot,
                   std::map<int, ParsedMaterial>& parsed);

/// Moves the accumulated geometry into the scene: boundaries first (one medium each), then opaque triangles;
/// warns about what was dropped or repaired.
void flatten_geometry(Context& ctx, const GeometryBuilder& geo);

}  // namespace snell::gltf_detail
