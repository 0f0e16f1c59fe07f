// One medium boundary prepared for the solver: double-precision triangle records (normals, bounding sphere,
// normal cone, flat flag, edge/vertex ownership) and the position–normal tree over them (method.md §7).
#pragma once

#include "scene/scene.h"

#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace snell::solver {

/// A bounding cone of unit normals: every normal n satisfies angle(n, axis) <= angle.
struct NormalCone {
    glm::dvec3 axis{0, 0, 1};
    double angle = 0.0;    ///< half-angle in [0, π]; π means "any direction"
    double cos_angle = 1;  ///< cos(angle), kept in step by set(): the culling tests work on cosines, not angles
    double sin_angle = 0;

    void set(const glm::dvec3& a, double half_angle) {
        axis = a;
        angle = half_angle;
        cos_angle = std::cos(half_angle);
        sin_angle = std::sin(half_angle);
    }
};

/// Smallest-ish cone containing both (method.md §7.3).
NormalCone cone_union(const NormalCone& a, const NormalCone& b);

/// Per-triangle solver record (method.md §7.1).
struct SolverTriangle {
    glm::dvec3 p0{0.0}, p1{0.0}, p2{0.0};
    glm::dvec3 n0{0.0}, n1{0.0}, n2{0.0};  ///< unit outward vertex normals
    glm::dvec3 ng{0.0};                    ///< unit outward geometric normal (from the winding)
    glm::dvec3 center{0.0};                ///< bounding sphere: centroid
    double radius = 0.0;                   ///< largest vertex distance from the centroid
    NormalCone cone;                       ///< contains every N_s over the triangle and N_g
    bool flat = true;                      ///< vertex normals within 1e-6 rad of N_g: 1-D solver
    bool sliver = false;                   ///< |e1×e2| < ε_area(|e1|²+|e2|²): skipped (counted)
    uint8_t owns_edge = 0;                 ///< bit i: this triangle owns edge i (opposite vertex i), §4.7
    uint8_t owns_vertex = 0;               ///< bit i: this triangle owns vertex i
    uint32_t scene_triangle = 0;
    uint32_t neighbor[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX};  ///< across edge i (opposite vertex i): the one
                                                                  ///< other triangle sharing it, by solver index
};

/// A position–normal tree node. Leaves hold 1..4 consecutive triangles.
struct PnNode {
    glm::dvec3 lo{0.0}, hi{0.0};  ///< AABB of the contained vertices
    glm::dvec3 center{0.0};       ///< bounding-sphere centre: the AABB centre, or a point nearer the smallest
                                  ///< enclosing ball's centre where that gives a smaller sphere (boundary_mesh.cpp)
    double radius = 0.0;          ///< largest distance from the centre to a contained vertex
    NormalCone cone;              ///< union of the triangle cones
    /// Geometric-normal slab (CPU traversal only, fused_cull.h): every triangle's N_g lies within `plane_spread`
    /// (= 2 sin(φ_g/2), a chord) of the unit `plane_axis`, and plane_axis·p ∈ [plane_lo, plane_hi] for every vertex.
    /// plane_spread < 0: the normals span a hemisphere or more (no slab test).
    glm::dvec3 plane_axis{0, 0, 1};
    double plane_lo = 0, plane_hi = 0, plane_spread = -1;
    uint32_t left = 0, right = 0;   ///< inner node: children (left is always this index + 1)
    uint32_t first = 0, count = 0;  ///< leaf: triangle range
    bool leaf() const { return count > 0; }
};

/// Build parameters of §7.4.
struct PnTreeOptions {
    double normal_scale = 0.1;  ///< s / S: weight of the mean-normal extents in the split (default 0.1·S)
    uint32_t leaf_size = 4;
};

/// A boundary ready for queries. Triangles are stored in tree (leaf) order.
struct BoundaryMesh {
    std::vector<SolverTriangle> triangles;
    std::vector<PnNode> nodes;  ///< depth-first; nodes[0] is the root
    uint32_t max_depth = 0;
    double eta = 1.0;              ///< int_ior / ext_ior
    double scale = 1.0;            ///< S: bounding-box diagonal
    glm::dvec3 bound_center{0.0};  ///< bounding sphere of the boundary (for sphere-light cap sampling)
    double bound_radius = 0.0;
    uint32_t boundary = 0;  ///< index into Scene::boundaries
    bool any_shading = false;
};

/// Builds the solver mesh and tree of scene.boundaries[boundary].
BoundaryMesh build_boundary_mesh(const Scene& scene, uint32_t boundary, const PnTreeOptions& options = {});

}  // namespace snell::solver
