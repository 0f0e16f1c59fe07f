// Builds per-triangle solver records (cones, spheres, ownership) and the position–normal tree (method.md §7).
//
// The tree is our own top-down median split over SIX extents (three of triangle centroids, three of mean normals
// scaled by s = 0.1·S), as §7.4 specifies and measured; Embree's rtcBuildBVH only sees 3-D boxes, so it cannot
// split on normals.
#include "solver/boundary_mesh.h"

#include "core/math.h"
#include "scene/mesh_topology.h"
#include "solver/scene_analysis.h"
#include "solver/solver_types.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>

namespace snell::solver {

namespace {

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
    // atan2 form: accurate for tiny and near-π angles, unlike acos of the dot product.
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

NormalCone triangle_cone(const SolverTriangle& t) {
    NormalCone c;
    glm::dvec3 axis = safe_normalize(t.n0 + t.n1 + t.n2 + t.ng, t.ng);
    double angle = std::max(
        {angle_between(axis, t.n0), angle_between(axis, t.n1), angle_between(axis, t.n2), angle_between(axis, t.ng)});
    // A cap narrower than a hemisphere is geodesically convex and holds every normalised interpolation of its
    // normals; a wider one does not, so it is widened to "any direction" (method.md §7.2).
    if (angle >= 0.5 * k_pi) angle = k_pi;
    c.set(axis, angle);
    return c;
}

struct BuildItem {
    glm::dvec3 centroid;
    glm::dvec3 mean_normal;
    uint32_t index;
};

}  // namespace

NormalCone cone_union(const NormalCone& a_in, const NormalCone& b_in) {
    const NormalCone& a = a_in.angle >= b_in.angle ? a_in : b_in;
    const NormalCone& b = a_in.angle >= b_in.angle ? b_in : a_in;
    if (a.angle >= k_pi) return a;
    double theta = angle_between(a.axis, b.axis);
    if (theta + b.angle <= a.angle) return a;
    NormalCone out;
    double angle = 0.5 * (theta + a.angle + b.angle);
    if (angle >= k_pi) {
        out.set(a.axis, k_pi);
        return out;
    }
    glm::dvec3 perp = b.axis - glm::dot(a.axis, b.axis) * a.axis;
    double len = glm::length(perp);
    if (len < 1e-15) {
        out.set(a.axis, std::min(k_pi, a.angle + b.angle + theta));  // θ ≈ 0 or π: keep a's axis
        return out;
    }
    double rot = angle - a.angle;
    glm::dvec3 axis = glm::normalize(std::cos(rot) * a.axis + std::sin(rot) * (perp / len));
    // Guard rounding: the result must contain both inputs.
    angle = std::max({angle, angle_between(axis, a.axis) + a.angle, angle_between(axis, b.axis) + b.angle});
    out.set(axis, std::min(angle, k_pi));
    return out;
}

namespace {

// --- the steps of build_boundary_mesh, in order ---------------------------------------------------------------

/// Welded vertex ids of a boundary's triangle corners, and the owner of each welded edge and vertex.
struct Ownership {
    std::vector<uint32_t> weld;  ///< per corner 3·t + k: its welded vertex id
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_owner;
    std::map<uint32_t, uint32_t> vertex_owner;
};

Ownership find_owners(const Scene& scene, const Boundary& b, const BoundaryMesh& mesh) {
    // Welded vertex ids for ownership (edge and vertex owners are the smallest incident triangle index).
    std::vector<glm::dvec3> positions;
    std::vector<uint32_t> corner_vertex;
    for (uint32_t t = 0; t < b.triangle_count; ++t)
        for (int k = 0; k < 3; ++k) positions.emplace_back(scene.positions[scene.triangles[b.first_triangle + t][k]]);
    std::vector<uint32_t> weld = weld_positions(positions, 1e-6 * mesh.scale);
    // Slivers are skipped by every query, so they own nothing: a sliver with the smallest index would otherwise
    // claim a shared edge or vertex and leave a gap there (hard_cases_geometry_test.cpp, DegenerateSliverTriangles).
    auto is_sliver = [&](uint32_t t) {
        glm::dvec3 e1 = positions[3 * t + 1] - positions[3 * t], e2 = positions[3 * t + 2] - positions[3 * t];
        return glm::length(glm::cross(e1, e2)) < tol::sliver * (glm::dot(e1, e1) + glm::dot(e2, e2));
    };
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_owner;
    std::map<uint32_t, uint32_t> vertex_owner;
    for (uint32_t t = 0; t < b.triangle_count; ++t)
        for (int k = 0; k < 3 && !is_sliver(t); ++k) {
            uint32_t v = weld[3 * t + uint32_t(k)];
            uint32_t a = weld[3 * t + uint32_t((k + 1) % 3)], c = weld[3 * t + uint32_t((k + 2) % 3)];
            vertex_owner.emplace(v, t);                // first (smallest) incident triangle wins
            edge_owner.emplace(std::minmax(a, c), t);  // edge opposite vertex k
        }
    return {std::move(weld), std::move(edge_owner), std::move(vertex_owner)};
}

/// The solver records of a boundary's triangles, in scene order; sets mesh.any_shading.
std::vector<SolverTriangle> solver_triangles(const Scene& scene, const Boundary& b, const Ownership& owners,
                                             BoundaryMesh& mesh) {
    const std::vector<uint32_t>& weld = owners.weld;
    const auto& edge_owner = owners.edge_owner;
    const auto& vertex_owner = owners.vertex_owner;
    std::vector<SolverTriangle> tris(b.triangle_count);
    for (uint32_t t = 0; t < b.triangle_count; ++t) {
        uint32_t st = b.first_triangle + t;
        const glm::uvec3& idx = scene.triangles[st];
        SolverTriangle& tr = tris[t];
        tr.scene_triangle = st;
        tr.p0 = glm::dvec3(scene.positions[idx.x]);
        tr.p1 = glm::dvec3(scene.positions[idx.y]);
        tr.p2 = glm::dvec3(scene.positions[idx.z]);
        glm::dvec3 e1 = tr.p1 - tr.p0, e2 = tr.p2 - tr.p0;
        glm::dvec3 cr = glm::cross(e1, e2);
        tr.sliver = glm::length(cr) < tol::sliver * (glm::dot(e1, e1) + glm::dot(e2, e2));
        tr.ng = safe_normalize(cr, glm::dvec3(0, 0, 1));
        tr.n0 = safe_normalize(glm::dvec3(scene.normals[idx.x]), tr.ng);
        tr.n1 = safe_normalize(glm::dvec3(scene.normals[idx.y]), tr.ng);
        tr.n2 = safe_normalize(glm::dvec3(scene.normals[idx.z]), tr.ng);
        tr.flat = triangle_is_flat(scene, st);
        if (tr.flat) tr.n0 = tr.n1 = tr.n2 = tr.ng;
        mesh.any_shading |= !tr.flat;
        tr.center = (tr.p0 + tr.p1 + tr.p2) / 3.0;
        tr.radius =
            std::max({glm::length(tr.p0 - tr.center), glm::length(tr.p1 - tr.center), glm::length(tr.p2 - tr.center)});
        tr.cone = triangle_cone(tr);
        for (int k = 0; k < 3; ++k) {
            uint32_t v = weld[3 * t + uint32_t(k)];
            uint32_t a = weld[3 * t + uint32_t((k + 1) % 3)], c = weld[3 * t + uint32_t((k + 2) % 3)];
            auto vo = vertex_owner.find(v);
            auto eo = edge_owner.find(std::minmax(a, c));
            if (vo != vertex_owner.end() && vo->second == t) tr.owns_vertex |= uint8_t(1u << k);
            if (eo != edge_owner.end() && eo->second == t) tr.owns_edge |= uint8_t(1u << k);
        }
    }
    return tris;
}

/// Builds mesh.nodes and mesh.triangles (tree order); returns the build items in the order the leaves hold them.
std::vector<BuildItem> build_tree(const std::vector<SolverTriangle>& tris, const PnTreeOptions& options,
                                  BoundaryMesh& mesh) {
    // --- tree: top-down median split on the largest of six extents ---------------------------------------------
    std::vector<BuildItem> items(tris.size());
    for (uint32_t t = 0; t < tris.size(); ++t)
        items[t] = {tris[t].center, safe_normalize(tris[t].n0 + tris[t].n1 + tris[t].n2, tris[t].ng), t};
    const double s = options.normal_scale * mesh.scale;
    mesh.triangles.reserve(tris.size());
    // Recursive, depth-first: a node's left child directly follows it. Depth is about log2(n/4), so recursion
    // is safe for any mesh the loader accepts.
    std::function<uint32_t(uint32_t, uint32_t, uint32_t)> build = [&](uint32_t begin, uint32_t end, uint32_t depth) {
        uint32_t id = uint32_t(mesh.nodes.size());
        mesh.nodes.emplace_back();
        mesh.max_depth = std::max(mesh.max_depth, depth);
        uint32_t n = end - begin;
        if (n <= options.leaf_size) {
            mesh.nodes[id].first = uint32_t(mesh.triangles.size());
            mesh.nodes[id].count = n;
            for (uint32_t i = begin; i < end; ++i) mesh.triangles.push_back(tris[items[i].index]);
            return id;
        }
        glm::dvec3 clo(1e300), chi(-1e300), nlo(1e300), nhi(-1e300);
        for (uint32_t i = begin; i < end; ++i) {
            clo = glm::min(clo, items[i].centroid), chi = glm::max(chi, items[i].centroid);
            nlo = glm::min(nlo, items[i].mean_normal), nhi = glm::max(nhi, items[i].mean_normal);
        }
        double ext[6] = {chi.x - clo.x,       chi.y - clo.y,       chi.z - clo.z,
                         s * (nhi.x - nlo.x), s * (nhi.y - nlo.y), s * (nhi.z - nlo.z)};
        int axis = int(std::max_element(ext, ext + 6) - ext);
        uint32_t mid = begin + n / 2;
        std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                         [axis](const BuildItem& a, const BuildItem& c) {
                             return axis < 3 ? a.centroid[axis] < c.centroid[axis]
                                             : a.mean_normal[axis - 3] < c.mean_normal[axis - 3];
                         });
        uint32_t left = build(begin, mid, depth + 1);
        uint32_t right = build(mid, end, depth + 1);
        mesh.nodes[id].left = left;
        mesh.nodes[id].right = right;
        return id;
    };
    if (!items.empty()) build(0, uint32_t(items.size()), 0);
    else mesh.nodes.emplace_back();
    return items;
}

void link_neighbors(BoundaryMesh& mesh, const std::vector<BuildItem>& items, const std::vector<uint32_t>& weld,
                    const std::vector<SolverTriangle>& tris) {
    // Neighbours across each welded edge, by solver (tree-order) index; an edge shared by more than two triangles
    // (non-manifold) has none. The leaves hold the triangles in the order `items` ended in.
    {
        std::vector<uint32_t> solver_index(tris.size());
        uint32_t next = 0;
        for (const PnNode& node : mesh.nodes)
            if (node.leaf())
                for (uint32_t i = 0; i < node.count; ++i) solver_index[items[node.first + i].index] = next++;
        std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<uint32_t, int>>> edges;
        for (uint32_t t = 0; t < tris.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                uint32_t a = weld[3 * t + uint32_t((k + 1) % 3)], c = weld[3 * t + uint32_t((k + 2) % 3)];
                edges[std::minmax(a, c)].emplace_back(solver_index[t], k);
            }
        for (const auto& [key, list] : edges)
            if (list.size() == 2) {
                mesh.triangles[list[0].first].neighbor[list[0].second] = list[1].first;
                mesh.triangles[list[1].first].neighbor[list[1].second] = list[0].first;
            }
    }
}

void fit_boxes_and_cones(BoundaryMesh& mesh) {
    // Bounds bottom-up (children have larger indices than their parent).
    for (size_t i = mesh.nodes.size(); i-- > 0;) {
        PnNode& node = mesh.nodes[i];
        node.lo = glm::dvec3(1e300);
        node.hi = glm::dvec3(-1e300);
        if (node.leaf()) {
            node.cone = mesh.triangles[node.first].cone;
            for (uint32_t t = node.first; t < node.first + node.count; ++t) {
                const SolverTriangle& tr = mesh.triangles[t];
                for (const glm::dvec3& p : {tr.p0, tr.p1, tr.p2})
                    node.lo = glm::min(node.lo, p), node.hi = glm::max(node.hi, p);
                node.cone = cone_union(node.cone, tr.cone);
            }
        } else if (!mesh.triangles.empty()) {
            const PnNode &l = mesh.nodes[node.left], &r = mesh.nodes[node.right];
            node.lo = glm::min(l.lo, r.lo), node.hi = glm::max(l.hi, r.hi);
            node.cone = cone_union(l.cone, r.cone);
        }
        node.center = 0.5 * (node.lo + node.hi);
    }
}

void fit_vertex_spheres(BoundaryMesh& mesh) {
    // Node spheres from the contained vertices (tighter than the half-diagonal), via each leaf's triangles.
    std::vector<uint32_t> parent(mesh.nodes.size(), UINT32_MAX);
    for (uint32_t i = 0; i < mesh.nodes.size(); ++i)
        if (!mesh.nodes[i].leaf() && !mesh.triangles.empty())
            parent[mesh.nodes[i].left] = parent[mesh.nodes[i].right] = i;
    for (uint32_t i = 0; i < mesh.nodes.size(); ++i) {
        if (!mesh.nodes[i].leaf()) continue;
        for (uint32_t t = mesh.nodes[i].first; t < mesh.nodes[i].first + mesh.nodes[i].count; ++t) {
            const SolverTriangle& tr = mesh.triangles[t];
            for (uint32_t a = i; a != UINT32_MAX; a = parent[a])
                for (const glm::dvec3& p : {tr.p0, tr.p1, tr.p2})
                    mesh.nodes[a].radius = std::max(mesh.nodes[a].radius, glm::length(p - mesh.nodes[a].center));
        }
    }
}

void shrink_spheres(BoundaryMesh& mesh, const std::vector<uint32_t>& range_lo, const std::vector<uint32_t>& range_hi) {
    // A smaller sphere where one is found: the box centre is far from the smallest enclosing ball's for slanted or
    // uneven clusters (the Pool's heightfield patches, its wall fans). Bădoiu–Clarkson steps, c += (p_far − c)/(k + 1),
    // approach that ball; whatever centre they reach, the radius is the farthest vertex from it, so the sphere bounds
    // the node either way. 32 steps get all but ~1% of the gain at 2x the build time (Pool: node visits per receiver
    // −15%, triangles tested −12%; bumpy sphere −2.5%). Every cull test, on both backends, sees the smaller sphere.
    std::vector<glm::dvec3> points;
    for (size_t i = 0; i < mesh.nodes.size() && !mesh.triangles.empty(); ++i) {
        PnNode& node = mesh.nodes[i];
        points.clear();
        for (uint32_t t = range_lo[i]; t < range_hi[i]; ++t)
            for (const glm::dvec3& p : {mesh.triangles[t].p0, mesh.triangles[t].p1, mesh.triangles[t].p2})
                points.push_back(p);
        glm::dvec3 c = node.center;
        for (int k = 1; k <= 32; ++k) {
            size_t far = 0;
            double best = -1;
            for (size_t j = 0; j < points.size(); ++j) {
                const double d = glm::dot(points[j] - c, points[j] - c);
                if (d > best) best = d, far = j;
            }
            c += (points[far] - c) / double(k + 1);
        }
        double r = 0;
        for (const glm::dvec3& p : points) r = std::max(r, glm::length(p - c));
        if (r < node.radius) node.center = c, node.radius = r;
    }
}

void fit_normal_slabs(BoundaryMesh& mesh, const std::vector<uint32_t>& range_lo,
                      const std::vector<uint32_t>& range_hi) {
    // Geometric-normal slabs, from each node's triangles.
    for (size_t i = 0; i < mesh.nodes.size() && !mesh.triangles.empty(); ++i) {
        PnNode& node = mesh.nodes[i];
        glm::dvec3 sum(0.0);
        for (uint32_t t = range_lo[i]; t < range_hi[i]; ++t) sum += mesh.triangles[t].ng;
        if (!(glm::length(sum) > 0)) continue;
        const glm::dvec3 axis = glm::normalize(sum);
        double min_cos = 1, lo = 1e300, hi = -1e300;
        for (uint32_t t = range_lo[i]; t < range_hi[i]; ++t) {
            const SolverTriangle& tr = mesh.triangles[t];
            min_cos = std::min(min_cos, glm::dot(axis, tr.ng));
            for (const glm::dvec3& p : {tr.p0, tr.p1, tr.p2})
                lo = std::min(lo, glm::dot(axis, p)), hi = std::max(hi, glm::dot(axis, p));
        }
        if (!(min_cos > 0)) continue;
        // |N_g − axis| = sqrt(2 − 2 cos) for unit vectors, widened by rounding.
        node.plane_axis = axis, node.plane_lo = lo, node.plane_hi = hi;
        node.plane_spread = std::sqrt(std::max(0.0, 2 - 2 * min_cos)) * (1 + 1e-12) + 1e-15;
    }
}

}  // namespace

BoundaryMesh build_boundary_mesh(const Scene& scene, uint32_t boundary, const PnTreeOptions& options) {
    const Boundary& b = scene.boundaries[boundary];
    BoundaryMesh mesh;
    mesh.boundary = boundary;
    mesh.eta = scene.media[b.medium].eta();
    Bounds3 bounds = triangle_bounds(scene, b.first_triangle, b.triangle_count);
    mesh.scale = std::max(bounds.diagonal(), 1e-30);
    mesh.bound_center = bounds.center();
    const Ownership owners = find_owners(scene, b, mesh);
    const std::vector<SolverTriangle> tris = solver_triangles(scene, b, owners, mesh);
    double rb = 0;
    for (const SolverTriangle& tr : tris)
        for (const glm::dvec3& p : {tr.p0, tr.p1, tr.p2}) rb = std::max(rb, glm::length(p - mesh.bound_center));
    mesh.bound_radius = rb;
    const std::vector<BuildItem> items = build_tree(tris, options, mesh);
    link_neighbors(mesh, items, owners.weld, tris);
    fit_boxes_and_cones(mesh);
    fit_vertex_spheres(mesh);
    // Each node's triangles (its leaves' ranges are contiguous: [first of its leftmost leaf, end of its rightmost)).
    std::vector<uint32_t> range_lo(mesh.nodes.size()), range_hi(mesh.nodes.size());
    for (size_t i = mesh.nodes.size(); i-- > 0 && !mesh.triangles.empty();) {
        const PnNode& node = mesh.nodes[i];
        range_lo[i] = node.leaf() ? node.first : range_lo[node.left];
        range_hi[i] = node.leaf() ? node.first + node.count : range_hi[node.right];
    }
    shrink_spheres(mesh, range_lo, range_hi);
    fit_normal_slabs(mesh, range_lo, range_hi);
    return mesh;
}

void SolverStats::merge(const SolverStats& o) {
    queries += o.queries;
    nodes_visited += o.nodes_visited;
    for (int i = 0; i < 4; ++i) nodes_culled[i] += o.nodes_culled[i], triangles_culled[i] += o.triangles_culled[i];
    stack_overflows += o.stack_overflows;
    spot_culled += o.spot_culled;
    triangles_tested += o.triangles_tested;
    triangles_solved += o.triangles_solved;
    triangles_excluded += o.triangles_excluded;
    newton_1d_iterations += o.newton_1d_iterations;
    gauss_newton_runs += o.gauss_newton_runs;
    gauss_newton_iterations += o.gauss_newton_iterations;
    gauss_newton_failures += o.gauss_newton_failures;
    subdivisions += o.subdivisions;
    subtriangles_excluded += o.subtriangles_excluded;
    krawczyk_tests += o.krawczyk_tests;
    uncertified_roots += o.uncertified_roots;
    roots += o.roots;
    duplicates_merged += o.duplicates_merged;
    rejected_sidedness += o.rejected_sidedness;
    clamped += o.clamped;
    root_overflows += o.root_overflows;
    pieces_traced += o.pieces_traced;
    piece_nodes += o.piece_nodes;
    piece_crossings += o.piece_crossings;
    fold_partners += o.fold_partners;
    chains_cut += o.chains_cut;
    pieces_shared += o.pieces_shared;
    for (int i = 0; i < 4; ++i) piece_ends[i] += o.piece_ends[i];
    curve_nodes += o.curve_nodes;
    curve_triangles += o.curve_triangles;
    curve_seeds += o.curve_seeds;
    curve_pieces += o.curve_pieces;
    curve_retraced += o.curve_retraced;
}

}  // namespace snell::solver
