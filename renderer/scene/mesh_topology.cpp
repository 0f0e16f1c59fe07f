// Welding, closedness/orientation of boundary shells and ray-parity containment (used by the loader).
#include "scene/mesh_topology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace snell {

namespace {

struct CellKey {
    int64_t x, y, z;
    bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash {
    size_t operator()(const CellKey& k) const {
        uint64_t h = uint64_t(k.x) * 73856093ull ^ uint64_t(k.y) * 19349663ull ^ uint64_t(k.z) * 83492791ull;
        return size_t(h ^ (h >> 29));
    }
};

uint64_t edge_key(uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

}  // namespace

std::vector<uint32_t> weld_positions(const std::vector<glm::dvec3>& positions, double tolerance) {
    std::vector<uint32_t> rep(positions.size());
    if (!(tolerance > 0)) {
        std::iota(rep.begin(), rep.end(), 0u);
        return rep;
    }
    std::unordered_map<CellKey, std::vector<uint32_t>, CellHash> grid;
    grid.reserve(positions.size());
    const double inv = 1.0 / tolerance;
    for (uint32_t i = 0; i < positions.size(); ++i) {
        const glm::dvec3& p = positions[i];
        CellKey c{int64_t(std::floor(p.x * inv)), int64_t(std::floor(p.y * inv)), int64_t(std::floor(p.z * inv))};
        uint32_t found = i;
        for (int dx = -1; dx <= 1 && found == i; ++dx)
            for (int dy = -1; dy <= 1 && found == i; ++dy)
                for (int dz = -1; dz <= 1 && found == i; ++dz) {
                    auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
                    if (it == grid.end()) continue;
                    for (uint32_t j : it->second)
                        if (glm::length(positions[j] - p) <= tolerance) {
                            found = j;
                            break;
                        }
                }
        rep[i] = found;
        if (found == i) grid[c].push_back(i);
    }
    return rep;
}

ShellReport check_shell(const std::vector<glm::dvec3>& positions, const std::vector<glm::uvec3>& triangles,
                        double tolerance) {
    ShellReport report;
    std::vector<uint32_t> rep = weld_positions(positions, tolerance);
    // For every undirected edge: how often it is used, and the net count of a→b minus b→a traversals.
    struct EdgeUse {
        uint32_t count = 0;
        int32_t direction = 0;
        uint32_t first_triangle = 0;
    };
    std::unordered_map<uint64_t, EdgeUse> edges;
    edges.reserve(triangles.size() * 2);
    std::vector<uint32_t> parent(triangles.size());
    std::iota(parent.begin(), parent.end(), 0u);
    for (uint32_t t = 0; t < triangles.size(); ++t) {
        const glm::uvec3& tri = triangles[t];
        uint32_t v[3] = {rep[tri.x], rep[tri.y], rep[tri.z]};
        const glm::dvec3 &p0 = positions[v[0]], &p1 = positions[v[1]], &p2 = positions[v[2]];
        report.signed_volume += glm::dot(p0, glm::cross(p1, p2)) / 6.0;
        for (int e = 0; e < 3; ++e) {
            uint32_t a = v[e], b = v[(e + 1) % 3];
            if (a == b) continue;  // collapsed by welding; the loader drops such triangles beforehand
            EdgeUse& use = edges[edge_key(a, b)];
            if (use.count == 0) use.first_triangle = t;
            else {
                uint32_t ra = find_root(parent, t), rb = find_root(parent, use.first_triangle);
                if (ra != rb) parent[ra] = rb;
            }
            ++use.count;
            use.direction += a < b ? 1 : -1;
        }
    }
    for (const auto& [key, use] : edges) {
        (void)key;
        if (use.count == 1) ++report.open_edges;
        else if (use.count > 2) ++report.nonmanifold_edges;
        else if (use.direction != 0) ++report.misoriented_edges;
    }
    for (uint32_t t = 0; t < triangles.size(); ++t)
        if (find_root(parent, t) == t) ++report.components;
    return report;
}

namespace {

/// Möller–Trumbore ray/triangle test in double; returns the hit distance or -1. `grazing` is set when the hit
/// lies within a relative 1e-9 of an edge (then the parity of this ray is unreliable).
double ray_triangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b,
                    const glm::dvec3& c, bool& grazing) {
    glm::dvec3 e1 = b - a, e2 = c - a;
    glm::dvec3 pv = glm::cross(d, e2);
    double det = glm::dot(e1, pv);
    double scale = glm::length(e1) * glm::length(e2);
    if (std::abs(det) <= 1e-14 * scale) return -1.0;  // ray parallel to the plane
    double inv = 1.0 / det;
    glm::dvec3 tv = o - a;
    double u = glm::dot(tv, pv) * inv;
    glm::dvec3 qv = glm::cross(tv, e1);
    double v = glm::dot(d, qv) * inv;
    const double edge_eps = 1e-9;
    if (u < -edge_eps || v < -edge_eps || u + v > 1 + edge_eps) return -1.0;
    double t = glm::dot(e2, qv) * inv;
    if (t <= 0) return -1.0;
    if (u < edge_eps || v < edge_eps || u + v > 1 - edge_eps) grazing = true;
    return t;
}

}  // namespace

bool point_inside_mesh(const glm::dvec3& p, const std::vector<glm::dvec3>& positions,
                       const std::vector<glm::uvec3>& triangles) {
    // Irrational-looking directions avoid axis-aligned edges of generated meshes.
    static const std::array<glm::dvec3, 5> dirs = {
        glm::normalize(glm::dvec3(0.5773, 0.3122, 0.7541)), glm::normalize(glm::dvec3(-0.6641, 0.4357, -0.2112)),
        glm::normalize(glm::dvec3(0.1278, -0.8823, 0.3391)), glm::normalize(glm::dvec3(-0.3311, -0.2417, -0.9012)),
        glm::normalize(glm::dvec3(0.8711, 0.1023, -0.4797))};
    int inside_votes = 0, valid_votes = 0;
    for (const glm::dvec3& d : dirs) {
        bool grazing = false;
        int hits = 0;
        for (const glm::uvec3& t : triangles)
            if (ray_triangle(p, d, positions[t.x], positions[t.y], positions[t.z], grazing) > 0) ++hits;
        if (grazing) continue;
        ++valid_votes;
        if (hits % 2 == 1) ++inside_votes;
        if (valid_votes == 3) break;
    }
    return valid_votes > 0 && 2 * inside_votes > valid_votes;
}

double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
    glm::dvec3 bp = p - b;
    double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
    glm::dvec3 cp = p - c;
    double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
    double denom = 1.0 / (va + vb + vc);
    return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

}  // namespace snell
