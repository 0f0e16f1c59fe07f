// Test support for the solver: in-memory boundary meshes (icospheres, bumpy spheres, single triangles), and the
// independent ground truth used against the solver: exhaustive seeding refined by Newton.
#pragma once

#include "core/rng.h"
#include "scene/scene.h"
#include "solver/boundary_mesh.h"
#include "solver/solver_types.h"
#include "solver/triangle_solve.h"

#include <functional>
#include <vector>

namespace snell::test {

/// A scene holding one closed medium boundary with the given geometry (no loader validation).
Scene boundary_scene(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                     const std::vector<glm::uvec3>& triangles, double eta);

/// Geodesic sphere: the icosahedron with each face split into n×n triangles (20·n² triangles), projected to
/// radius r(direction) with analytic or area-weighted normals. `radius` defaults to a unit sphere.
Scene geodesic_sphere_scene(int n, double eta, bool smooth_normals,
                            const std::function<double(const glm::dvec3&)>& radius = {});

/// The W09 bumpy sphere analogue: 9680 triangles (n = 22), radius 9.33–10.62, area-weighted normals.
Scene bumpy_sphere_scene(double eta = 1.5);
double bumpy_radius(const glm::dvec3& dir);

/// One solver triangle from corner positions and (optionally) vertex normals; ownership of all edges/vertices.
solver::SolverTriangle make_triangle(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                     const glm::dvec3* n0 = nullptr, const glm::dvec3* n1 = nullptr,
                                     const glm::dvec3* n2 = nullptr);

/// Ground truth for one triangle: damped GN from the centroids of a grid×grid subdivision (grid² seeds), accepted
/// by §4.7 tests 1–3 and an inside test with zero band, de-duplicated within `dedupe`.
std::vector<glm::dvec3> exhaustive_roots(const solver::SolverTriangle& t, const solver::TriangleQuery& q, int grid,
                                         double dedupe);

/// One-to-one pairing of found roots with true roots within `tol`: a maximum bipartite matching, so that a root
/// found twice (or two found roots near one true root) can never stand in for a true root that was missed.
struct RootMatch {
    int matched = 0;           ///< pairs (each true root and each found root in at most one)
    int missed = 0;            ///< true roots with no partner
    int unmatched = 0;         ///< found roots with no partner: spurious, or duplicates of a matched root
    int duplicates = 0;        ///< of `unmatched`, those within `tol` of some true root (a root found twice)
    std::vector<int> partner;  ///< for each found root, the index of its true root, or −1
};
RootMatch match_roots(const std::vector<glm::dvec3>& truth, const std::vector<glm::dvec3>& found, double tol);

/// Recall counters of the solver against the exhaustive truth, summed over configurations.
struct RecallTally {
    int configs = 0;      ///< configurations compared
    int truth_roots = 0;  ///< true roots (grid 12, plus solver roots that grid 64 confirms)
    int found = 0;        ///< true roots paired one-to-one with a solver root
    int missed = 0;       ///< true roots without a partner
    int spurious = 0;     ///< solver roots without a partner (not a root, or a root returned twice)
    int duplicates = 0;   ///< of `spurious`, the roots returned twice
    int nan = 0;          ///< solver roots with a non-finite position
    int multi = 0;        ///< configurations whose truth holds two roots or more (the fold cases)
};

/// Solves one shading triangle with each of `oracles` (tallies[k] for oracles[k]) and pairs the roots one-to-one
/// with exhaustive_roots(grid 12) within 1e-6. A solver root that the grid lacks is looked for at grid 64 and,
/// if found there, joins the truth for every oracle (the grid's miss, not the solver's). Misses are printed when
/// SNELL_SOLVER_VERBOSE is set.
void tally_recall(const solver::SolverTriangle& t, const solver::TriangleQuery& q,
                  const std::vector<solver::Oracle>& oracles, RecallTally* tallies);

solver::TriangleQuery make_query(const glm::dvec3& v, const glm::dvec3& l, double eta, double scale = 1.0);

/// A query-ready boundary made of hand-built triangles (kept as given: their ownership bits decide shared edges)
/// under one leaf node whose box, sphere and cone bound them all. S is the triangles' bounding-box diagonal.
solver::BoundaryMesh triangle_mesh(const std::vector<solver::SolverTriangle>& triangles, double eta);

/// One random shading-normal configuration of tests/solver/shading_solver_test.cpp: a unit-size triangle in z = 0
/// whose vertex normals have tangential parts uniform in [−s, s] (s in [s_lo, s_hi]), V at depth
/// depth_lo–depth_hi below a target point near the triangle, L at distance 1–10 above it.
struct ShadingConfig {
    solver::SolverTriangle t;
    solver::TriangleQuery q;
};
ShadingConfig random_shading_config(Rng& rng, double eta, double s_lo, double s_hi, double depth_lo, double depth_hi);

/// Independent Snell check at a connection: refract the light's propagation direction −w_l through the unit
/// outward normal n (index 1 → η) with core/optics.h and return |refracted − w_v|; +∞ under TIR or when the
/// light arrives from inside.
double snell_mismatch(const glm::dvec3& w_l, const glm::dvec3& w_v, const glm::dvec3& n, double eta);

/// Parent index of every tree node (UINT32_MAX for the root).
std::vector<uint32_t> node_parents(const solver::BoundaryMesh& mesh);

/// solver::find_connections into a fresh vector; `stats` (optional) accumulates the counters.
std::vector<solver::Connection> connect(const solver::BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& l,
                                        const solver::SolverOptions& o = {}, solver::SolverStats* stats = nullptr);

/// Brute force: every triangle solved, no tree, no culls.
solver::SolverOptions no_culling(solver::Oracle oracle = solver::Oracle::heuristic);

/// Every field of the connection is finite.
bool finite(const solver::Connection& c);

/// A triangle much larger than the configurations it serves, in z = 0 with N_g = +z: flat, or the same plane marked
/// as shading-normal (constant normals) so that the 2-D Gauss–Newton path runs on a problem with a known answer.
solver::SolverTriangle plane_triangle(bool shading, double half = 100.0);

/// The shading normal a root at P needs: N_s ∥ −(η w_v + w_l) for η > 1 and ∥ +(η w_v + w_l) for η < 1.
glm::dvec3 required_normal(const glm::dvec3& p, const glm::dvec3& v, const glm::dvec3& l, double eta);

/// A unit-size shading triangle in z = 0 with roots at barycentrics b[0] and b[1] by construction (vertex normals
/// solved so that the interpolated normal is the needed one there; b[2] gets a needed normal tilted by `tilt`, so it
/// is no root). False when the construction fails or a vertex normal leaves the facet's side.
bool constructed_pair(const glm::dvec3& v, const glm::dvec3& l, double eta, const glm::dvec2 b[3], double tilt,
                      solver::SolverTriangle& t);

}  // namespace snell::test
