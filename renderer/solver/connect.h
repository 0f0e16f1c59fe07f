// The per-receiver query (method.md §9.1): every refraction connection V–P–L through one boundary mesh, each
// with its effective distance D, Fresnel transmittance and certification flag. Visibility is the renderer's job.
#pragma once

#include "solver/boundary_mesh.h"
#include "solver/cull.h"
#include "solver/solver_types.h"
#include "solver/triangle_solve.h"
#include "shared/layouts.h"

#include <vector>

namespace snell::solver {

/// Largest number of connections kept per query; more are counted in SolverStats::root_overflows. The one value
/// both back ends use (shaders/shared/layouts.h, where the GLSL twin's lists take their size from it).
inline constexpr size_t k_max_connections = gpu_layout::SNELL_MAX_CONNECTIONS;

/// Segment V–L against a triangle's plane (Möller–Trumbore, double): the straight connection of an index-matched
/// boundary, at parameter s ∈ (0, 1); whether it lies inside the triangle is the caller's ownership test. For a light
/// at infinity, `l` is the unit ω_L and the ray V + s·ω_L, s > 0, is cut instead.
bool segment_hits_plane(const SolverTriangle& t, const glm::dvec3& v, const glm::dvec3& l, glm::dvec3& p,
                        bool l_at_infinity = false);

/// Completes a root of triangle `triangle` for receiver `v` and light point `l` into a connection: directions,
/// cosines, Fresnel transmittance and the effective distance (flat closed form, ray differentials, or the straight
/// line of an index-matched boundary). False when a leg vanishes, the light leg grazes, or D is not finite.
/// `l_at_infinity`: `l` is the unit direction ω_L towards a directional light; D is then D∞ (method.md §8.4).
bool build_connection(const BoundaryMesh& mesh, uint32_t triangle, const Root& r, const glm::dvec3& v,
                      const glm::dvec3& l, const SolverOptions& o, Connection& c, SolverStats& stats,
                      bool l_at_infinity = false);

/// Finds all connections from receiver `v` (inside the medium) to light point `l` (outside), or, with
/// `l_at_infinity`, to a light at infinity in the unit direction `l` (ω_L, from the scene towards the light).
/// `out` is cleared. With `spot` (a spot light at `l`), the nodes and triangles outside its outer cone are culled
/// (cull_spot_cone): only roots whose spot falloff is exactly 0 are left out, so a caller that weighs each root by the
/// falloff gets the same sum. Not for roots that are followed beyond their receiver (root_curve.h's pieces run on into
/// the cone), and never with a light at infinity.
void find_connections(const BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& l, const SolverOptions& o,
                      std::vector<Connection>& out, SolverStats& stats, bool l_at_infinity = false,
                      const SpotCone* spot = nullptr);

}  // namespace snell::solver
