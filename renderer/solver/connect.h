// The per-receiver query (method.md §9.1): every refraction connection V–P–L through one boundary mesh, each
// with its effective distance D, Fresnel transmittance and certification flag. Visibility is the renderer's job.
#pragma once

#include "solver/boundary_mesh.h"
#include "solver/solver_types.h"

#include <vector>

namespace snell::solver {

/// Largest number of connections kept per query; more are counted in SolverStats::root_overflows.
inline constexpr size_t k_max_connections = 16;

/// Finds all connections from receiver `v` (inside the medium) to light point `l` (outside). `out` is cleared.
void find_connections(const BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& l, const SolverOptions& o,
                      std::vector<Connection>& out, SolverStats& stats);

} // namespace snell::solver
