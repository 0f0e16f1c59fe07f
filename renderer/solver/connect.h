// The per-receiver query (method.md §9.1): every refraction connection V–P–L through one boundary mesh, each
// with its effective distance D, Fresnel transmittance and certification flag. Visibility is the renderer's job.
#pragma once

#include "solver/boundary_mesh.h"
#include "solver/solver_types.h"
#include "solver/triangle_solve.h"

#include <vector>

namespace snell::solver {

/// Largest number of connections kept per query; more are counted in SolverStats::root_overflows.
inline constexpr size_t k_max_connections = 16;

/// Segment V–L against a triangle's plane (Möller–Trumbore, double): the straight connection of an index-matched
/// boundary, at parameter s ∈ (0, 1); whether it lies inside the triangle is the caller's ownership test.
bool segment_hits_plane(const SolverTriangle& t, const glm::dvec3& v, const glm::dvec3& l, glm::dvec3& p);

/// Completes a root of triangle `triangle` for receiver `v` and light point `l` into a connection: directions,
/// cosines, Fresnel transmittance and the effective distance (flat closed form, ray differentials, or the straight
/// line of an index-matched boundary). False when a leg vanishes, the light leg grazes, or D is not finite.
bool build_connection(const BoundaryMesh& mesh, uint32_t triangle, const Root& r, const glm::dvec3& v, const glm::dvec3& l,
                      const SolverOptions& o, Connection& c, SolverStats& stats);

/// Finds all connections from receiver `v` (inside the medium) to light point `l` (outside). `out` is cleared.
void find_connections(const BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& l, const SolverOptions& o,
                      std::vector<Connection>& out, SolverStats& stats);

} // namespace snell::solver
