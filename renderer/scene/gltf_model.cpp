// Converts a parsed tinygltf model into the flat Scene: node graph and transforms, accessors with full range
// checks, primitives, materials and media, lights and the camera. Every rejection names the glTF element.
#include "core/math.h"
#include "scene/gltf_internal.h"
#include "scene/volume_scatter.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <optional>
#include <tiny_gltf.h>

namespace snell::gltf_detail {

namespace {

std::string idx(const char* array, size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

std::string named(const char* array, size_t i, const std::string& name) {
    return idx(array, i) + (name.empty() ? "" : " '" + name + "'");
}

int component_size(int component_type) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

int component_count(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
    }
}

/// Size in bytes of one element, including the column padding glTF requires for small matrices.
size_t element_size(int type, int component_type) {
    size_t cs = size_t(component_size(component_type));
    if (type == TINYGLTF_TYPE_MAT2 && cs == 1) return 8;
    if (type == TINYGLTF_TYPE_MAT3 && cs == 1) return 12;
    if (type == TINYGLTF_TYPE_MAT3 && cs == 2) return 24;
    return cs * size_t(component_count(type));
}

/// Bytes the LAST element occupies: matrix columns are padded to 4 bytes, but the final column needs no
/// trailing padding (so a 2-element MAT2 of bytes fits in 8 + 6 = 14 bytes).
size_t element_extent(int type, int component_type) {
    size_t cs = size_t(component_size(component_type));
    if (type == TINYGLTF_TYPE_MAT2 && cs == 1) return 4 + 2;
    if (type == TINYGLTF_TYPE_MAT3 && cs == 1) return 8 + 3;
    if (type == TINYGLTF_TYPE_MAT3 && cs == 2) return 16 + 6;
    return element_size(type, component_type);
}

/// Checks a buffer view against its buffer; returns the view.
const tinygltf::BufferView& checked_view(const Context& ctx, const tinygltf::Model& m, int view, const std::string& who) {
    if (view < 0 || size_t(view) >= m.bufferViews.size())
        ctx.error(who, "bufferView " + std::to_string(view) + " does not exist");
    const tinygltf::BufferView& bv = m.bufferViews[size_t(view)];
    std::string el = idx("bufferViews", size_t(view));
    if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size())
        ctx.error(el, "buffer " + std::to_string(bv.buffer) + " does not exist");
    if (bv.byteLength == 0) ctx.error(el, "byteLength is 0");
    size_t buffer_size = m.buffers[size_t(bv.buffer)].data.size();
    if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset)
        ctx.error(el, "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " + std::to_string(bv.byteLength) +
                          " exceeds buffers[" + std::to_string(bv.buffer) + "] length " + std::to_string(buffer_size));
    if (bv.byteStride != 0 && (bv.byteStride < 4 || bv.byteStride > 252 || bv.byteStride % 4 != 0))
        ctx.error(el, "byteStride " + std::to_string(bv.byteStride) + " is not a multiple of 4 in [4, 252]");
    return bv;
}

/// Structural check of one accessor (types, alignment, every range); reads no data.
void check_accessor_structure(const Context& ctx, const tinygltf::Model& m, size_t a) {
    const tinygltf::Accessor& acc = m.accessors[a];
    std::string el = idx("accessors", a);
    int cs = component_size(acc.componentType);
    if (cs == 0) ctx.error(el, "invalid componentType " + std::to_string(acc.componentType));
    if (component_count(acc.type) == 0) ctx.error(el, "invalid type");
    if (acc.count == 0) ctx.error(el, "count is 0");
    if (acc.normalized && (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                           acc.componentType == TINYGLTF_COMPONENT_TYPE_INT ||
                           acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        ctx.error(el, "normalized is only allowed for 8- and 16-bit integer components");
    size_t esize = element_size(acc.type, acc.componentType);
    if (acc.bufferView >= 0) {
        const tinygltf::BufferView& bv = checked_view(ctx, m, acc.bufferView, el);
        size_t stride = bv.byteStride ? bv.byteStride : esize;
        if (bv.byteStride && bv.byteStride < esize)
            ctx.error(el, "bufferView byteStride " + std::to_string(bv.byteStride) + " is smaller than the element size " + std::to_string(esize));
        if (acc.byteOffset % size_t(cs) != 0 || (bv.byteOffset + acc.byteOffset) % size_t(cs) != 0)
            ctx.error(el, "byteOffset is not aligned to the component size " + std::to_string(cs));
        if (bv.byteStride && bv.byteStride % size_t(cs) != 0)
            ctx.error(el, "byteStride is not a multiple of the component size");
        // byteOffset + stride·(count−1) + elementSize ≤ byteLength, without overflow.
        size_t extent = element_extent(acc.type, acc.componentType);
        if (acc.count > (size_t(1) << 40) || acc.byteOffset > bv.byteLength ||
            stride * (acc.count - 1) > bv.byteLength - acc.byteOffset ||
            extent > bv.byteLength - acc.byteOffset - stride * (acc.count - 1))
            ctx.error(el, "byteOffset " + std::to_string(acc.byteOffset) + " + stride " + std::to_string(stride) +
                              "·(count " + std::to_string(acc.count) + " − 1) + element " + std::to_string(esize) +
                              " exceeds bufferViews[" + std::to_string(acc.bufferView) + "].byteLength " +
                              std::to_string(bv.byteLength));
    } else if (acc.byteOffset != 0 && !acc.sparse.isSparse) {
        ctx.error(el, "byteOffset without a bufferView");
    }
    if (acc.sparse.isSparse) {
        const auto& sp = acc.sparse;
        std::string sel = el + ".sparse";
        if (sp.count < 1 || size_t(sp.count) > acc.count)
            ctx.error(sel, "count " + std::to_string(sp.count) + " is outside [1, " + std::to_string(acc.count) + "]");
        int ics = component_size(sp.indices.componentType);
        if (sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            ctx.error(sel + ".indices", "componentType must be an unsigned integer type");
        const auto& iv = checked_view(ctx, m, sp.indices.bufferView, sel + ".indices");
        const auto& vv = checked_view(ctx, m, sp.values.bufferView, sel + ".values");
        if (iv.byteStride || vv.byteStride) ctx.error(sel, "sparse bufferViews must not have byteStride");
        if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0) ctx.error(sel, "negative byteOffset");
        size_t ioff = size_t(sp.indices.byteOffset), voff = size_t(sp.values.byteOffset);
        if (ioff > iv.byteLength || size_t(sp.count) * size_t(ics) > iv.byteLength - ioff)
            ctx.error(sel + ".indices", "range exceeds its bufferView");
        if (voff > vv.byteLength || size_t(sp.count) * esize > vv.byteLength - voff)
            ctx.error(sel + ".values", "range exceeds its bufferView");
        if (ioff % size_t(ics) || voff % size_t(cs)) ctx.error(sel, "byteOffset is not aligned");
    }
}

double read_component(const uint8_t* p, int component_type, bool normalized) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return double(f); }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return double(v); }
    case TINYGLTF_COMPONENT_TYPE_INT: { int32_t v; std::memcpy(&v, p, 4); return double(v); }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : double(v); }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : double(v); }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : double(*p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v = int8_t(*p); return normalized ? std::max(v / 127.0, -1.0) : double(v); }
    default: return 0.0;
    }
}

uint32_t read_index(const uint8_t* p, int component_type) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    default: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    }
}

/// Reads an accessor (already structurally checked) as doubles, applying sparse substitution.
std::vector<double> read_accessor(const Context& ctx, const tinygltf::Model& m, size_t a) {
    const tinygltf::Accessor& acc = m.accessors[a];
    const int n = component_count(acc.type);
    const int cs = component_size(acc.componentType);
    if (acc.count * size_t(n) > ctx.limits.max_triangles * 9)
        ctx.error(idx("accessors", a), "count " + std::to_string(acc.count) + " exceeds the scene size cap");
    std::vector<double> out(acc.count * size_t(n), 0.0);
    if (acc.bufferView >= 0) {
        const auto& bv = m.bufferViews[size_t(acc.bufferView)];
        const uint8_t* base = m.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + acc.byteOffset;
        size_t stride = bv.byteStride ? bv.byteStride : element_size(acc.type, acc.componentType);
        // Matrix columns start at 4-byte boundaries; other types are tightly packed components.
        int rows = acc.type == TINYGLTF_TYPE_MAT2 ? 2 : acc.type == TINYGLTF_TYPE_MAT3 ? 3 : acc.type == TINYGLTF_TYPE_MAT4 ? 4 : n;
        size_t column_bytes = (size_t(rows * cs) + 3) & ~size_t(3);
        if (rows == n) column_bytes = size_t(n * cs);
        for (size_t i = 0; i < acc.count; ++i)
            for (int c = 0; c < n; ++c) {
                size_t offset = size_t(c / rows) * column_bytes + size_t((c % rows) * cs);
                out[i * size_t(n) + size_t(c)] = read_component(base + i * stride + offset, acc.componentType, acc.normalized);
            }
    }
    if (acc.sparse.isSparse) {
        const auto& sp = acc.sparse;
        const auto& iv = m.bufferViews[size_t(sp.indices.bufferView)];
        const auto& vv = m.bufferViews[size_t(sp.values.bufferView)];
        const uint8_t* ib = m.buffers[size_t(iv.buffer)].data.data() + iv.byteOffset + size_t(sp.indices.byteOffset);
        const uint8_t* vb = m.buffers[size_t(vv.buffer)].data.data() + vv.byteOffset + size_t(sp.values.byteOffset);
        int ics = component_size(sp.indices.componentType);
        int64_t previous = -1;
        for (int k = 0; k < sp.count; ++k) {
            uint32_t target = read_index(ib + size_t(k * ics), sp.indices.componentType);
            if (target >= acc.count || int64_t(target) <= previous)
                ctx.error(idx("accessors", a) + ".sparse.indices", "index " + std::to_string(target) +
                                                                       " is out of range or not strictly increasing");
            previous = target;
            for (int c = 0; c < n; ++c)
                out[size_t(target) * size_t(n) + size_t(c)] =
                    read_component(vb + (size_t(k) * size_t(n) + size_t(c)) * size_t(cs), acc.componentType, acc.normalized);
        }
    }
    for (size_t i = 0; i < out.size(); ++i)
        if (!std::isfinite(out[i]))
            ctx.error(idx("accessors", a), "element " + std::to_string(i / size_t(n)) + " is not a finite number");
    return out;
}

/// Reads a VEC3 FLOAT vertex attribute.
std::vector<glm::dvec3> read_vec3(const Context& ctx, const tinygltf::Model& m, int a, const std::string& who) {
    if (a < 0 || size_t(a) >= m.accessors.size()) ctx.error(who, "accessor " + std::to_string(a) + " does not exist");
    const auto& acc = m.accessors[size_t(a)];
    if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        ctx.error(who, "accessors[" + std::to_string(a) + "] must be VEC3 of FLOAT");
    std::vector<double> raw = read_accessor(ctx, m, size_t(a));
    std::vector<glm::dvec3> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) out[i] = {raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]};
    return out;
}

/// Reads triangle indices and checks each against the vertex count.
std::vector<uint32_t> read_indices(const Context& ctx, const tinygltf::Model& m, int a, size_t vertex_count,
                                   const std::string& who) {
    if (a < 0 || size_t(a) >= m.accessors.size()) ctx.error(who, "indices accessor " + std::to_string(a) + " does not exist");
    const auto& acc = m.accessors[size_t(a)];
    std::string el = idx("accessors", size_t(a));
    if (acc.type != TINYGLTF_TYPE_SCALAR ||
        (acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
         acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
         acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
        acc.normalized)
        ctx.error(who, el + " used as indices must be SCALAR unsigned byte/short/int, not normalized");
    if (acc.bufferView >= 0 && m.bufferViews[size_t(acc.bufferView)].byteStride != 0)
        ctx.error(who, el + " used as indices must not have a byteStride");
    std::vector<double> raw = read_accessor(ctx, m, size_t(a));
    std::vector<uint32_t> out(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] >= double(vertex_count))
            ctx.error(who, "index " + std::to_string(uint64_t(raw[i])) + " at position " + std::to_string(i) +
                               " is out of range (" + std::to_string(vertex_count) + " vertices)");
        out[i] = uint32_t(raw[i]);
    }
    return out;
}

// --- tinygltf::Value helpers (Get() asserts on non-objects in tinygltf 2.7: always check first) -------------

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

/// A material as snell sees it: a medium boundary (with its medium) or an opaque Lambertian surface.
struct ParsedMaterial {
    Material material;
    Medium medium;  ///< valid when material.kind == boundary
};

glm::vec3 texture_mean(Context& ctx, const tinygltf::Model& m, int texture, const std::string& who) {
    if (texture < 0 || size_t(texture) >= m.textures.size())
        ctx.error(who, "texture " + std::to_string(texture) + " does not exist");
    int source = m.textures[size_t(texture)].source;
    if (source == -1) return glm::vec3(1.0f);  // no image (an extension may supply one): white
    if (source < 0 || size_t(source) >= m.images.size())
        ctx.error(idx("textures", size_t(texture)), "image source " + std::to_string(source) + " does not exist");
    const tinygltf::Image& img = m.images[size_t(source)];
    if (img.image.empty() || img.component != 4 || img.bits != 8) {
        ctx.warn_once("undecoded:" + std::to_string(source), idx("images", size_t(source)) +
                                                                  " is not a PNG snell decodes: its material uses baseColorFactor alone");
        return glm::vec3(1.0f);
    }
    glm::dvec3 sum(0.0);
    size_t n = size_t(img.width) * size_t(img.height);
    if (img.image.size() < 4 * n) return glm::vec3(1.0f);
    auto to_linear = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) sum[k] += to_linear(img.image[4 * i + size_t(k)] / 255.0);
    return glm::vec3(sum / double(std::max<size_t>(n, 1)));
}

ParsedMaterial parse_material(Context& ctx, const tinygltf::Model& m, int index) {
    ParsedMaterial out;
    if (index < 0) {  // glTF default material: white, opaque
        out.material.name = "default";
        out.material.albedo = glm::vec3(1.0f);
        return out;
    }
    const tinygltf::Material& mat = m.materials[size_t(index)];
    std::string who = named("materials", size_t(index), mat.name);
    out.material.name = mat.name.empty() ? idx("materials", size_t(index)) : mat.name;

    // Every texture reference must resolve, even those snell does not use.
    for (int t : {mat.pbrMetallicRoughness.baseColorTexture.index, mat.pbrMetallicRoughness.metallicRoughnessTexture.index,
                  mat.normalTexture.index, mat.occlusionTexture.index, mat.emissiveTexture.index})
        if (t >= 0 && size_t(t) >= m.textures.size()) ctx.error(who, "texture " + std::to_string(t) + " does not exist");

    const auto& bcf = mat.pbrMetallicRoughness.baseColorFactor;
    glm::vec3 albedo(1.0f);
    if (!bcf.empty()) {
        if (bcf.size() != 4) ctx.error(who, "baseColorFactor must have 4 components");
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(bcf[size_t(k)]) || bcf[size_t(k)] < 0 || bcf[size_t(k)] > 1)
                ctx.error(who, "baseColorFactor must lie in [0, 1]");
            albedo[k] = float(bcf[size_t(k)]);
        }
    }

    double transmission = 0, thickness = 0, ior = 1.5;
    const tinygltf::Value* tr = ext_object(mat.extensions, "KHR_materials_transmission");
    const tinygltf::Value* vol = ext_object(mat.extensions, "KHR_materials_volume");
    const tinygltf::Value* ior_ext = ext_object(mat.extensions, "KHR_materials_ior");
    const tinygltf::Value* med = ext_object(mat.extensions, "SNELL_medium");
    const tinygltf::Value* scatter = ext_object(mat.extensions, "KHR_materials_volume_scatter");
    for (auto [ptr, name] : {std::pair{tr, "KHR_materials_transmission"}, std::pair{vol, "KHR_materials_volume"},
                             std::pair{ior_ext, "KHR_materials_ior"}, std::pair{med, "SNELL_medium"},
                             std::pair{scatter, "KHR_materials_volume_scatter"}})
        if (ptr && !ptr->IsObject()) ctx.error(who, std::string(name) + " is not an object");
    if (tr) {
        transmission = number_field(ctx, *tr, "transmissionFactor", who + " KHR_materials_transmission").value_or(0.0);
        if (transmission < 0 || transmission > 1) ctx.error(who, "transmissionFactor must lie in [0, 1]");
    }
    if (vol) {
        thickness = number_field(ctx, *vol, "thicknessFactor", who + " KHR_materials_volume").value_or(0.0);
        if (thickness < 0) ctx.error(who, "thicknessFactor must be >= 0");
    }
    if (ior_ext) ior = number_field(ctx, *ior_ext, "ior", who + " KHR_materials_ior").value_or(1.5);
    if (ior != 0.0 && ior < 1.0) ctx.error(who, "KHR_materials_ior ior " + std::to_string(ior) + " must be 0 or >= 1");
    std::optional<glm::dvec3> attenuation_color;
    std::optional<double> attenuation_distance;
    if (vol) {
        attenuation_color = vec3_field(ctx, *vol, "attenuationColor", who + " KHR_materials_volume");
        attenuation_distance = number_field(ctx, *vol, "attenuationDistance", who + " KHR_materials_volume");
        if (attenuation_color &&
            (glm::any(glm::lessThan(*attenuation_color, glm::dvec3(0.0))) || glm::any(glm::greaterThan(*attenuation_color, glm::dvec3(1.0)))))
            ctx.error(who, "attenuationColor must lie in [0, 1]");
        if (attenuation_distance && !(*attenuation_distance > 0)) ctx.error(who, "attenuationDistance must be > 0");
    }
    // The Khronos draft's scattering (volume_scatter.h). Its multi-scatter albedo was `multiscatterColor` in the draft
    // of PR #2453 and is `multiscatterColorFactor` at the PR's head: both are read, one at a time.
    glm::dvec3 multiscatter(0.0);
    double anisotropy = 0.0;
    if (scatter) {
        std::string sw = who + " KHR_materials_volume_scatter";
        auto old_name = vec3_field(ctx, *scatter, "multiscatterColor", sw);
        auto new_name = vec3_field(ctx, *scatter, "multiscatterColorFactor", sw);
        if (old_name && new_name) ctx.error(sw, "has both multiscatterColor and multiscatterColorFactor (one name of the draft's multi-scatter albedo)");
        multiscatter = old_name ? *old_name : new_name.value_or(glm::dvec3(0.0));
        if (glm::any(glm::lessThan(multiscatter, glm::dvec3(0.0))) || glm::any(glm::greaterThan(multiscatter, glm::dvec3(1.0))))
            ctx.error(sw, std::string(old_name ? "multiscatterColor" : "multiscatterColorFactor") + " must lie in [0, 1]");
        anisotropy = number_field(ctx, *scatter, "scatterAnisotropy", sw).value_or(0.0);
        if (!(anisotropy > -1.0 && anisotropy < 1.0)) ctx.error(sw, "scatterAnisotropy must lie in (-1, 1)");
        if (scatter->Has("multiscatterColorTexture"))
            ctx.warn_once("scatter-texture:" + who, sw + ": multiscatterColorTexture is not read (the factor alone is used)");
    }

    bool boundary = transmission > 0 && thickness > 0;
    if (!boundary) {
        if (scatter)
            ctx.warn_once("scatter-opaque:" + who, who + ": KHR_materials_volume_scatter is ignored: the material is not a medium "
                                                         "boundary (it needs transmission and a volume thickness)");
        if (transmission > 0)
            ctx.warn_once("thin:" + who, who + ": transmission without KHR_materials_volume thickness is rendered as an opaque surface");
        if (mat.pbrMetallicRoughness.baseColorTexture.index >= 0) {
            albedo *= texture_mean(ctx, m, mat.pbrMetallicRoughness.baseColorTexture.index, who);
            ctx.warn_once("texture", "base colour textures are averaged to their mean colour (no texture lookups)");
        }
        out.material.kind = SurfaceKind::opaque;
        out.material.albedo = albedo;
        return out;
    }

    out.material.kind = SurfaceKind::boundary;
    if (ior == 0.0) ctx.error(who, "ior 0 (a perfect mirror in KHR_materials_ior) is invalid for a medium boundary");
    Medium& medium = out.medium;
    medium.name = out.material.name;
    medium.int_ior = ior;
    medium.ext_ior = 1.0;
    if (med) {
        std::string mw = who + " SNELL_medium";
        medium.sigma_s = vec3_field(ctx, *med, "sigmaS", mw).value_or(glm::dvec3(0.0));
        medium.sigma_a = vec3_field(ctx, *med, "sigmaA", mw).value_or(glm::dvec3(0.0));
        medium.g = number_field(ctx, *med, "g", mw).value_or(0.0);
        if (glm::any(glm::lessThan(medium.sigma_s, glm::dvec3(0.0))) || glm::any(glm::lessThan(medium.sigma_a, glm::dvec3(0.0))))
            ctx.error(mw, "sigmaS and sigmaA must be >= 0");
        if (!(medium.g > -1.0 && medium.g < 1.0)) ctx.error(mw, "g must lie in (-1, 1)");
        // SNELL_medium states σ_s, σ_a and g exactly, the draft a perceived colour through an approximate
        // conversion that may still change: the project's own statement wins.
        if (scatter)
            ctx.warn_once("scatter-medium:" + who, who + ": has both SNELL_medium and KHR_materials_volume_scatter: "
                                                         "SNELL_medium is used, KHR_materials_volume_scatter is ignored");
    } else if (scatter) {
        // σ_t from KHR_materials_volume's attenuation, which now counts scattering as well (the draft's "Attenuation").
        glm::dvec3 c = attenuation_color.value_or(glm::dvec3(1.0));
        glm::dvec3 sigma_t(0.0);
        if (attenuation_distance) {
            if (glm::any(glm::lessThanEqual(c, glm::dvec3(0.0))))
                ctx.error(who, "attenuationColor 0 with a finite attenuationDistance means infinite extinction");
            sigma_t = -glm::log(c) / *attenuation_distance;
        }
        apply_volume_scatter(medium, sigma_t, multiscatter, anisotropy);
        if (!glm::any(glm::greaterThan(medium.sigma_s, glm::dvec3(0.0))))
            ctx.warn(who + ": KHR_materials_volume_scatter gives sigma_s = 0 (multiscatterColor 0 or no attenuationDistance): "
                           "nothing will single-scatter");
    } else {
        // Absorption only, from the ratified volume extension: sigma_a = -ln(c)/d (infinite d: no absorption).
        glm::dvec3 c = attenuation_color.value_or(glm::dvec3(1.0));
        if (attenuation_distance) {
            if (glm::any(glm::lessThanEqual(c, glm::dvec3(0.0))))
                ctx.error(who, "attenuationColor 0 with a finite attenuationDistance means infinite absorption");
            medium.sigma_a = -glm::log(c) / *attenuation_distance;
        }
        ctx.warn(who + ": no SNELL_medium, so sigma_s = 0 and nothing will single-scatter (absorption only)");
    }
    return out;
}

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
                ctx.error(idx("nodes", size_t(child)), "has two parents (nodes[" + std::to_string(parent[size_t(child)]) +
                                                          "] and nodes[" + std::to_string(i) + "])");
            parent[size_t(child)] = int(i);
        }
        if (n.mesh >= 0 && size_t(n.mesh) >= m.meshes.size()) ctx.error(who, "mesh " + std::to_string(n.mesh) + " does not exist");
        if (n.mesh < -1) ctx.error(who, "mesh index is negative");
        if (n.camera >= 0 && size_t(n.camera) >= m.cameras.size()) ctx.error(who, "camera " + std::to_string(n.camera) + " does not exist");
        if (n.skin >= 0 && size_t(n.skin) >= m.skins.size()) ctx.error(who, "skin " + std::to_string(n.skin) + " does not exist");
    }
    // With single parents, a cycle is a parent chain that never reaches a root.
    for (size_t i = 0; i < count; ++i) {
        size_t steps = 0;
        for (int p = parent[i]; p >= 0; p = parent[size_t(p)])
            if (++steps > count) ctx.error(idx("nodes", i), "is part of a node loop (the node graph must be acyclic)");
    }
    std::vector<int> roots;
    if (m.scenes.empty()) {
        if (m.defaultScene >= 0) ctx.error("scene", "default scene " + std::to_string(m.defaultScene) + " does not exist");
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
        if (parent[size_t(r)] >= 0) ctx.error(who, "node " + std::to_string(r) + " is not a root (it is a child of nodes[" +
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
            if (!std::isfinite(l.color[size_t(k)]) || l.color[size_t(k)] < 0) ctx.error(lw, "color must be finite and >= 0");
            color[k] = l.color[size_t(k)];
        }
    }
    if (!std::isfinite(l.intensity) || l.intensity < 0) ctx.error(lw, "intensity must be finite and >= 0");
    light.intensity = color * l.intensity;
    if (const tinygltf::Value* sphere = ext_object(l.extensions, "SNELL_light_sphere")) {
        if (light.type != LightType::point) ctx.error(lw, "SNELL_light_sphere applies to point lights only, not " + l.type);
        if (!sphere->IsObject()) ctx.error(lw, "SNELL_light_sphere is not an object");
        light.radius = number_field(ctx, *sphere, "radius", lw + " SNELL_light_sphere").value_or(0.0);
        if (light.radius < 0) ctx.error(lw, "SNELL_light_sphere radius must be >= 0");
    }
    light.position = glm::dvec3(world[3]);
    if (light.type != LightType::point) {
        // Directional and spot lights shine along the node's local −Z, a direction (scale does not move it).
        const glm::dvec3 minus_z = -glm::dvec3(world[2]);
        const double len = glm::length(minus_z);
        if (!(len > 0) || !std::isfinite(len)) ctx.error(who, "the transform of " + lw + " has no -Z direction (zero scale)");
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

void add_primitive(Context& ctx, const tinygltf::Model& m, GeometryBuilder& geo, size_t node, size_t mesh_index,
                   size_t prim_index, const glm::dmat4& world, std::map<int, uint32_t>& material_slot,
                   std::map<int, ParsedMaterial>& parsed) {
    const tinygltf::Primitive& prim = m.meshes[mesh_index].primitives[prim_index];
    std::string who = named("meshes", mesh_index, m.meshes[mesh_index].name) + ".primitives[" + std::to_string(prim_index) + "]";
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES) {
        ctx.warn(who + ": mode " + std::to_string(mode) + " is not TRIANGLES; skipped");
        return;
    }
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
        ctx.warn(who + ": no POSITION attribute; skipped");
        return;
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

    if (!parsed.count(prim.material)) parsed[prim.material] = parse_material(ctx, m, prim.material);  // default material
    const ParsedMaterial& pm = parsed[prim.material];
    if (!material_slot.count(prim.material)) {
        material_slot[prim.material] = uint32_t(ctx.scene->materials.size());
        ctx.scene->materials.push_back(pm.material);
    }
    uint32_t slot = material_slot[prim.material];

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

} // namespace

void convert_model(Context& ctx, const tinygltf::Model& m) {
    Scene& scene = *ctx.scene;
    for (size_t a = 0; a < m.accessors.size(); ++a) check_accessor_structure(ctx, m, a);
    for (size_t v = 0; v < m.bufferViews.size(); ++v) checked_view(ctx, m, int(v), idx("bufferViews", v));
    for (const std::string& req : m.extensionsRequired) {
        static const std::set<std::string> supported = {"KHR_materials_ior", "KHR_materials_transmission",
                                                        "KHR_materials_volume", "KHR_materials_volume_scatter",
                                                        "KHR_lights_punctual"};
        if (!supported.count(req)) ctx.error("extensionsRequired", "requires unsupported extension " + req);
    }

    // Data of every accessor (finite floats, sparse indices), used or not: a broken file is broken.
    for (size_t a = 0; a < m.accessors.size(); ++a) (void)read_accessor(ctx, m, a);
    for (size_t t = 0; t < m.textures.size(); ++t) {
        const tinygltf::Texture& tex = m.textures[t];
        if (tex.source < -1 || tex.source >= int(m.images.size()))
            ctx.error(idx("textures", t), "image source " + std::to_string(tex.source) + " does not exist");
        if (tex.sampler < -1 || tex.sampler >= int(m.samplers.size()))
            ctx.error(idx("textures", t), "sampler " + std::to_string(tex.sampler) + " does not exist");
    }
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
    if (!have_camera) scene.camera_from_file = false;
}

} // namespace snell::gltf_detail
