// Accessors and buffer views: structural checks of every range (types, alignment, strides, sparse storage) and
// the reading of their data as finite doubles, vertex attributes and triangle indices.
#include "scene/gltf_convert.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace snell::gltf_detail {

namespace {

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

}  // namespace

/// Checks a buffer view against its buffer; returns the view.
const tinygltf::BufferView& checked_view(const Context& ctx, const tinygltf::Model& m, int view,
                                         const std::string& who) {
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
    if (acc.normalized &&
        (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || acc.componentType == TINYGLTF_COMPONENT_TYPE_INT ||
         acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        ctx.error(el, "normalized is only allowed for 8- and 16-bit integer components");
    size_t esize = element_size(acc.type, acc.componentType);
    if (acc.bufferView >= 0) {
        const tinygltf::BufferView& bv = checked_view(ctx, m, acc.bufferView, el);
        size_t stride = bv.byteStride ? bv.byteStride : esize;
        if (bv.byteStride && bv.byteStride < esize)
            ctx.error(el, "bufferView byteStride " + std::to_string(bv.byteStride) +
                              " is smaller than the element size " + std::to_string(esize));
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

namespace {

double read_component(const uint8_t* p, int component_type, bool normalized) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return double(f);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
        int32_t v;
        std::memcpy(&v, p, 4);
        return double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : double(*p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v = int8_t(*p);
        return normalized ? std::max(v / 127.0, -1.0) : double(v);
    }
    default: return 0.0;
    }
}

uint32_t read_index(const uint8_t* p, int component_type) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
    }
    default: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
    }
    }
}

}  // namespace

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
        int rows = acc.type == TINYGLTF_TYPE_MAT2   ? 2
                   : acc.type == TINYGLTF_TYPE_MAT3 ? 3
                   : acc.type == TINYGLTF_TYPE_MAT4 ? 4
                                                    : n;
        size_t column_bytes = (size_t(rows * cs) + 3) & ~size_t(3);
        if (rows == n) column_bytes = size_t(n * cs);
        for (size_t i = 0; i < acc.count; ++i)
            for (int c = 0; c < n; ++c) {
                size_t offset = size_t(c / rows) * column_bytes + size_t((c % rows) * cs);
                out[i * size_t(n) + size_t(c)] =
                    read_component(base + i * stride + offset, acc.componentType, acc.normalized);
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
                ctx.error(idx("accessors", a) + ".sparse.indices",
                          "index " + std::to_string(target) + " is out of range or not strictly increasing");
            previous = target;
            for (int c = 0; c < n; ++c)
                out[size_t(target) * size_t(n) + size_t(c)] = read_component(
                    vb + (size_t(k) * size_t(n) + size_t(c)) * size_t(cs), acc.componentType, acc.normalized);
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
    if (a < 0 || size_t(a) >= m.accessors.size())
        ctx.error(who, "indices accessor " + std::to_string(a) + " does not exist");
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

}  // namespace snell::gltf_detail
