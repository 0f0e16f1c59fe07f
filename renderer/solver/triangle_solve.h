// Solving one triangle for refraction points: 1-D bracketed Newton on flat triangles (method.md §3), damped
// Gauss–Newton on shading-normal triangles (§4) with the heuristic subdivision oracle (§5.2), acceptance with the
// half-open ownership inside test (§4.7). The guaranteed oracle is in krawczyk.h.
#pragma once

#include "solver/boundary_mesh.h"
#include "solver/solver_types.h"

#include <glm/glm.hpp>
#include <vector>

namespace snell::solver {

/// A candidate root before effective distance and Fresnel: the point, its barycentrics and flags.
struct Root {
    glm::dvec3 p{0.0};
    glm::dvec2 uv{0.0};
    bool certified = true;
};

/// Per-query context for one triangle solve.
struct TriangleQuery {
    glm::dvec3 v{0.0};
    glm::dvec3 l{0.0};           ///< the light point L, or the unit direction ω_L towards a light at infinity
    bool l_at_infinity = false;  ///< directional light: every w_L is the fixed l, d_L is infinite (method.md §8.4)
    double eta = 1.5;
    double sigma = 1.0;
    double eps_len = 1e-9;  ///< ε_len = 1e-9·S
};

/// Residual F(u, v) = H(P) + σN_s(u, v) and what it is made of, at barycentrics (u, v) of the triangle.
struct Residual {
    glm::dvec3 f{0.0};
    glm::dvec3 p{0.0}, w_v{0.0}, w_l{0.0}, h_tilde{0.0}, n_tilde{0.0}, n_s{0.0};
    double d_v = 0, d_l = 0, h_len = 0, n_len = 0;
    bool valid = false;  ///< false when |V − P|, |L − P|, |h̃| or |Ñ| vanishes
};

/// The light leg from P: L − P for a light point, the fixed unit ω_L for a light at infinity. Its sign against any
/// normal says on which side of that normal's plane through P the light lies, for both kinds.
inline glm::dvec3 light_offset(const glm::dvec3& l, bool l_at_infinity, const glm::dvec3& p) {
    return l_at_infinity ? l : l - p;
}
inline glm::dvec3 light_offset(const TriangleQuery& q, const glm::dvec3& p) {
    return light_offset(q.l, q.l_at_infinity, p);
}

Residual evaluate_residual(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv);

/// Analytic 3×2 Jacobian [∂F/∂u, ∂F/∂v] at a valid residual (method.md §4.2).
void residual_jacobian(const SolverTriangle& t, const TriangleQuery& q, const Residual& r, glm::dvec3& du,
                       glm::dvec3& dv);

/// Barycentrics (u, v) of a point in the triangle's plane.
glm::dvec2 barycentrics(const SolverTriangle& t, const glm::dvec3& p);

/// The straight-line seed (§4.3): where the segment V–L crosses the triangle plane, in barycentrics.
glm::dvec2 straight_line_seed(const SolverTriangle& t, const TriangleQuery& q);

/// Outcome of the half-open inside test (§4.7 item 4).
bool inside_owned(const SolverTriangle& t, const glm::dvec2& uv, double beta);

/// §3: the unique root of a flat triangle's plane (may be outside the triangle). Returns false when the light is
/// on or below the plane or the receiver above it; a receiver on the plane is pushed under it (effective_receiver).
/// `iterations` counts Newton steps, then the bisections that finish a root K_1D Newton steps left short of
/// convergence: a returned root always has |f| < τ_1D or is resolved to rounding level (never unconverged).
/// `seed` (optional): a point near the root to start from instead of the straight-line crossing (Newton stays
/// bracketed, so a poor seed costs iterations, never the root).
bool solve_flat_plane(const SolverTriangle& t, const TriangleQuery& q, glm::dvec3& p, uint32_t& iterations,
                      const glm::dvec3* seed = nullptr);

/// §4.4 damped Gauss–Newton from `uv` with the step clamp scaled to `scale` (sub-triangle size in barycentric
/// units). Returns true on convergence to |F| < residual_tolerance (τ_F in all but near-degenerate cases), after
/// which up to three more steps polish the root to rounding level; `uv` holds the result.
bool gauss_newton(const SolverTriangle& t, const TriangleQuery& q, glm::dvec2& uv, double scale, SolverStats& stats);

/// The §4.7 acceptance tests 1–3 (residual, mirror root, S1–S5) at a converged (u, v).
bool accept_root(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv, SolverStats& stats);

/// A sub-triangle in the parent's barycentric coordinates.
struct SubTriangle {
    glm::dvec2 a{0.0}, b{1.0, 0.0}, c{0.0, 1.0};
    int depth = 0;
};

/// The heuristic oracle's decision for a sub-triangle.
enum class HeuristicVerdict {
    split,        ///< subdivide into 4
    accept,       ///< solve here (solid-angle test or depth cap): possibly several roots, both seeds run
    at_most_one,  ///< solve here; no fold inside, so at most one root
};
HeuristicVerdict heuristic_verdict(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, double kappa,
                                   int cap);

/// True when the parent-barycentric point lies in the sub-triangle.
bool inside_sub(const SubTriangle& s, const glm::dvec2& uv);

/// §5.2 heuristic oracle: true when one Gauss–Newton suffices for this sub-triangle.
bool heuristic_accepts(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, double kappa, int cap);

/// det(BᵀJ): the residual's Jacobian projected on the facet's tangent basis B at (u, v). Its sign tells the two
/// roots born at a fold apart (it vanishes at the fold). False when the residual is invalid there.
bool projected_jacobian_det(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv, double& det);

/// True when det(Bᵀ J) of the projected residual keeps one sign, well away from zero, over the sub-triangle's
/// corners and centroid (no fold inside: at most one root).
bool jacobian_keeps_sign(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, double ratio);

/// Clamps a parent-barycentric point into the sub-triangle.
glm::dvec2 clamp_into(const SubTriangle& s, const glm::dvec2& uv);

/// Splits into the four midpoint children.
void split4(const SubTriangle& s, SubTriangle out[4]);

/// Appends the roots of one triangle (flat or shading) to `roots` (deduplicated by the caller).
void solve_triangle(const SolverTriangle& t, const TriangleQuery& q, const SolverOptions& o, std::vector<Root>& roots,
                    SolverStats& stats);

/// Edge-band half-width and dedupe radius β = max(ε_len, 10·τ_F·d_V) (§1.6).
double band_width(const TriangleQuery& q, const glm::dvec3& p);

/// |F| below which (u, v) counts as a root: τ_F, or F's rounding floor where a leg is so short that τ_F is out of
/// reach in double precision (V within about 1e-6·|P| of the surface).
double residual_tolerance(const TriangleQuery& q, const Residual& r);

/// The receiver as the solver uses it for triangle t: within ε_len of the plane (either side) it is pushed to
/// depth 2ε_len along −N_g, clear of the ε_len floor on d_V even at normal incidence (method.md §10: error
/// O(ε_len)); any other V is returned unchanged.
glm::dvec3 effective_receiver(const SolverTriangle& t, const glm::dvec3& v, double eps_len);

}  // namespace snell::solver
