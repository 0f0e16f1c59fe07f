// Finding, without anchors, roots on every arc of an eye segment's root curve that crosses a triangle edge, so
// that the renderer can credit the pieces through them with probability 1 (docs/volume_estimator.md "Curve search").
//
// For a receiver line O + t·d and a shading-normal triangle, a point P(u, v) of the triangle is a root for some
// receiver of the line exactly when the light refracted at P (direction w_V, Snell's law about the shading normal)
// meets the line: φ(u, v) = (P − O)·(w_V × d) = 0, with the meeting point in front of P. The roots of the whole
// segment form the curve φ = 0 on the mesh; every piece (root_curve.h) is an arc of it. The search visits every
// triangle whose refracted beam can reach the segment, finds where φ changes sign along its edges (at the vertices
// and edge midpoints), and returns the roots there. It depends on the line and the light point only, never on the
// anchors: a piece is in its set or not whatever the random numbers, which keeps the estimator unbiased however many
// pieces it misses (those are left to the anchors).
#pragma once

#include "solver/boundary_mesh.h"
#include "solver/root_curve.h"
#include "solver/solver_types.h"

#include <functional>
#include <glm/glm.hpp>
#include <vector>

namespace snell::solver {

/// φ at barycentrics (u, v) of a triangle for a receiver line: `valid` when the light lies outside the shading
/// normal's plane and refracts (no total internal reflection); `t` is the line parameter nearest to the refracted ray
/// and `s` the distance along that ray (a root needs s > 0).
struct LineResidual {
    bool valid = false;
    double phi = 0, t = 0, s = 0;
};

LineResidual line_residual(const SolverTriangle& tri, double eta, const ReceiverLine& line, const glm::dvec3& l,
                           const glm::dvec2& uv);

/// Where the root curve crosses an edge: a root of receiver line.at(t) on `triangle` (its owner) at barycentrics
/// `uv` (point `p`), on branch `sign`, found without an anchor. complete_curve_seed makes it a connection.
struct CurveSeed {
    double t = 0;
    uint32_t triangle = 0;
    glm::dvec2 uv{0.0};
    glm::dvec3 p{0.0};
    int sign = 0;
};

/// The curve seeds of `line` (light point `l`, or the unit ω_L with line.l_at_infinity): on every shading-normal
/// triangle whose refracted beam can reach [line.t_lo, line.t_hi], each sign change of φ between a vertex and an edge
/// midpoint of an edge it owns, solved along the edge; kept when the meeting point lies in front of P and on the
/// segment, this triangle or its neighbour across the edge owns it, and it is not next to a fold (where the branch
/// sign is unreliable). In the order of a depth-first tree traversal. Counts `curve_nodes`, `curve_triangles` and
/// `curve_seeds` in `stats`.
void find_curve_seeds(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l,
                      std::vector<CurveSeed>& out, SolverStats& stats);

/// The seed polished by Gauss–Newton at its receiver, accepted by the point solver's tests and still owned by its
/// triangle, completed into a connection (build_connection). False when any of that fails.
bool complete_curve_seed(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l,
                         const SolverOptions& o, const CurveSeed& seed, Connection& root, SolverStats& stats);

/// What is integrated along a piece, at one of its nodes (the renderer: transmittance · σ_s · radiance there).
using NodeValue = std::function<glm::dvec3(const PieceNode&)>;

/// The sum of the integrals of the pieces trace_curve_pieces found, and of their quadrature error estimates.
struct CurvePieces {
    glm::dvec3 value{0.0}, error{0.0};
};

/// The pieces through the seeds, in order: a seed on a piece already in `found` (on_piece, ends widened by `slack`)
/// is skipped; otherwise it is completed (complete_curve_seed; dropped if that fails or lands on the other branch)
/// and its piece traced with its fold partners (trace_fold_chain); each new piece is integrated whole
/// (integrate_piece_corrected, `sigma` the transmittance's rate) and appended to `found`, unless same_piece finds it
/// there already (a trace ends only to its resolution, so a seed just past an end is not recognised beforehand): then
/// the longer of the two traces is kept and credited once. Deterministic in the line, the light point and the seeds;
/// counts `curve_pieces` and `curve_retraced`.
CurvePieces trace_curve_pieces(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l,
                               const SolverOptions& o, const TraceOptions& to, const std::vector<CurveSeed>& seeds,
                               double slack, const NodeValue& value, const glm::dvec3& sigma,
                               std::vector<TracedPiece>& found, SolverStats& stats);

}  // namespace snell::solver
