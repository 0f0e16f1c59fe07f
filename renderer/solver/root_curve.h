// Following one refraction root along a line of receivers V(t) = o + t·d (an eye segment in a medium) from the
// root a point query found, to the ends of its piece, and the quadrature over t that matches those ends
// (convergence.md; Holzschuch 2015: one triangle's contribution is smooth in t where its root exists).
//
// A *piece* is a maximal t-interval on which one root of one triangle exists, stays inside the triangle (the
// half-open ownership test), and keeps the sign of det(BᵀJ) (shading normals: the two roots born at a fold have
// opposite signs, so a piece ends at a fold instead of turning back into the other root). Every root lies on
// exactly one piece, so an estimator that credits a root found at a random anchor t_k with the piece's integral
// divided by the anchor's probability of landing on the piece is unbiased (volume_estimator.md in docs/).
#pragma once

#include "solver/boundary_mesh.h"
#include "solver/solver_types.h"
#include "solver/triangle_solve.h"
#include "shared/layouts.h"

#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <vector>

namespace snell::solver {

/// Why a traced half piece ended.
enum class PieceEnd : uint32_t {
    segment = 0,   ///< at the end of the receiver line; the last node lies there
    edge = 1,      ///< the root crossed an edge out of the triangle: the end is where the barycentric crosses 0
    vanished = 2,  ///< no root any more (a fold, the light leg grazing, sidedness): bracketed by halving
    budget = 3,    ///< the node budget ran out (counted in SolverStats::piece_ends[3]; should stay 0)
};

/// The receiver line, t ∈ [t_lo, t_hi], with `dir` a unit vector.
struct ReceiverLine {
    glm::dvec3 origin{0.0}, dir{0.0, 0.0, 1.0};
    double t_lo = 0, t_hi = 1;
    bool l_at_infinity = false;  ///< the light its receivers connect to is at infinity (the `l` passed is then ω_L)
    glm::dvec3 at(double t) const { return origin + t * dir; }
};

/// Step control for following a root. Every length is a fraction of the line's length t_hi − t_lo.
struct TraceOptions {
    // The defaults are the host/device constants of shaders/shared/layouts.h (f32 there, so both back ends step alike).
    double target_change = gpu_layout::SNELL_TRACE_TARGET_CHANGE;  ///< shading normals: relative change of 1/D per step
    double target_change_flat =
        gpu_layout::SNELL_TRACE_TARGET_CHANGE_FLAT;            ///< flat triangles: the same (smooth up to the edges)
    double target_move = gpu_layout::SNELL_TRACE_TARGET_MOVE;  ///< flat triangles: barycentric distance per step
    double first_step = gpu_layout::SNELL_TRACE_FIRST_STEP;    ///< the first step from the anchor (×2 per slow step)
    double first_step_flat = gpu_layout::SNELL_TRACE_FIRST_STEP_FLAT;
    double max_step = gpu_layout::SNELL_TRACE_MAX_STEP;  ///< the largest step (exp(−σ_t t) and phase vary)
    double max_step_flat = gpu_layout::SNELL_TRACE_MAX_STEP_FLAT;
    double vanish_resolution =
        gpu_layout::SNELL_TRACE_VANISH_RESOLUTION;  ///< a vanishing end is bracketed to this (error ∝ √)
    int max_nodes = 1024;                           ///< per half piece
    /// Fold partners also at kinks (find_fold_partner): the curve search's chains, credited with 1. Off for the
    /// anchors' experimental chains (--fold-chains), credited with P(hull): longer chains there raised their entry
    /// bias on sphere_1280 from within noise to +1.6% (VolumeEstimators, the no_chains case).
    bool kink_partners = false;
};

/// TraceOptions::vanish_resolution where the CPU's curve search runs: the middle branches near a cusp it exists to find
/// are a few 10⁻⁵ of their segment long (one of the bumpy sphere's, 3·10⁻⁵, was traced at the default 10⁻⁵ as one
/// node and half its length, its partners unresolved); at 10⁻⁷ its four pieces close up end to end.
inline constexpr double k_curve_search_vanish_resolution = 1e-7;

/// One point of a half piece: the receiver parameter and the completed connection there.
struct PieceNode {
    double t = 0;
    Connection c;
};

/// The nodes from the anchor to one end (t monotone away from nodes[0].t), and that end.
struct HalfPiece {
    std::vector<PieceNode> nodes;
    double t_end = 0;
    PieceEnd end = PieceEnd::segment;
};

/// A whole piece: its ends, its branch (branch_sign) and its nodes in ascending t (both halves joined).
struct TracedPiece {
    double t_min = 0, t_max = 0;
    int sign = 0;
    std::vector<PieceNode> nodes;
};

/// The query of triangle `t` for receiver `v` as the point solver sees it (the receiver moved ε_len off the triangle's
/// plane, method.md §10), with the mesh's η and its sign σ.
TriangleQuery make_receiver_query(const BoundaryMesh& mesh, const SolverTriangle& t, const glm::dvec3& v,
                                  const glm::dvec3& l, bool l_at_infinity);

/// Whether a root on `triangle` is followed as a shading-normal root (Gauss–Newton across neighbours, branch signs,
/// short-piece rule) rather than a flat one: a triangle with shading normals in a medium that is not index-matched.
bool follows_shading_normals(const BoundaryMesh& mesh, uint32_t triangle);

/// The branch of a root: the sign of det(BᵀJ) at it for shading-normal triangles (the two roots born at a fold
/// have opposite signs), 0 for flat and index-matched ones.
int branch_sign(const BoundaryMesh& mesh, const Connection& root, const glm::dvec3& v, const glm::dvec3& l,
                bool l_at_infinity = false);

/// True when `root` of the receiver at t (branch `sign`) lies on piece x: a flat piece keeps one triangle, whose
/// plane has one root per receiver; a shading-normal piece must pass within a node spacing (at least `closeness`
/// times the triangle's size, a quarter by default) of the root on the same branch.
/// `slack` widens the piece's t-range at both ends (a trace's ends are resolved only to
/// TraceOptions::vanish_resolution).
bool on_piece(const BoundaryMesh& mesh, const TracedPiece& x, double t, const Connection& root, int sign,
              double slack = 0, double closeness = 0.25);

/// True when traced pieces x and y are the same piece traced twice: the same branch, one t-range inside the other
/// (widened by `slack`; pieces that only overlap are distinct, root_curve.cpp says why), and positions at the middle of
/// the overlap within a node spacing (at least a quarter of the triangle's size) of each other, as on_piece compares a
/// root with a piece.
bool same_piece(const BoundaryMesh& mesh, const TracedPiece& x, const TracedPiece& y, double slack);

/// Follows the root of `start` (found for receiver line.at(t0) and light point l) in direction ±1 until its piece
/// ends. Counts nodes, ends and solver work in `stats`.
void trace_half_piece(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t0,
                      const Connection& start, int direction, const SolverOptions& o, const TraceOptions& to,
                      HalfPiece& out, SolverStats& stats);

/// At the fold where half piece `h` of a shading-normal root on branch `sign` vanished, the other root born there
/// (branch −sign): near a fold t_f the two roots are one smooth curve P(σ) in σ = ±√|t_f − t|, so the partner at a
/// node's t is P(−σ) of the quadratic through three of its nodes, polished by Gauss–Newton. Tried at nodes with σ
/// about ½, ¼ and ⅛ of the half's σ-extent (near the fold the two roots are too close to tell apart). Where that
/// fails or the half has fewer than three nodes, and `kinks`, the fold may be a kink of the normals at an edge, where
/// the other root is born in the neighbour (root_curve.cpp, find_kink_partner): searched there. True with the
/// receiver's t and the partner's connection; false when no root of the other branch is found.
bool find_fold_partner(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, const HalfPiece& h,
                       int sign, const SolverOptions& o, double& t_partner, Connection& partner, SolverStats& stats,
                       bool kinks = false);

/// Pieces one chain may hold (the entry piece and those reached through folds from it). A bound only, against a
/// cycle the de-duplication missed: at 8 the bumpy sphere (48², 16 spp) cut 1 chain in 6 648 partners, at 64 none
/// (`fold_chains_cut` in --stats; the image was the same, the 9th partner lay on a piece already found).
inline constexpr size_t k_max_chain = 64;

/// A half piece's integral and its quadrature's error estimate (integrate_half_piece_corrected), as the caller of
/// trace_fold_chain computes them.
struct HalfIntegral {
    glm::dvec3 value{0.0}, error{0.0};
};

/// What trace_fold_chain followed: the chain's t-hull (the union of its pieces' ranges, connected: consecutive pieces
/// meet at a fold), its number of new pieces and the sums of their halves' integrals.
struct FoldChain {
    double t_min = 1e300, t_max = -1e300;
    size_t pieces = 0;
    glm::dvec3 value{0.0}, error{0.0};
};

/// The chain of the root `root` of receiver line.at(t) on branch `sign`: its piece and, when `follow_folds`, through
/// every fold where a piece of the chain vanishes, the piece of the other root born there (find_fold_partner), and so
/// on, up to k_max_chain pieces (a partner past that is counted in stats.chains_cut: the chain would depend on its
/// entry piece). Each half piece is handed to `on_half` as soon as it is traced (the caller integrates it); each new
/// piece is appended to `found`, and a partner already on a piece of `found` is not followed again. The entry piece
/// is always followed (the caller checks it against `found`).
///
/// The integrating estimator credits the chain with P(an anchor lands on its t-hull), unbiased only if the chain
/// traced from any of its pieces is the same. It is not: a partner found from one piece often does not find that
/// piece back (typically a cusp's short middle branch, too short for three nodes), which biases the bumpy sphere's
/// mean by about +0.12% against the estimator without chains (docs/volume_estimator.md "Fold chains";
/// RootCurve.DISABLED_FoldChainIsTheSameFromEachOfItsPieces shows it).
FoldChain trace_fold_chain(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t,
                           const Connection& root, int sign, const SolverOptions& o, const TraceOptions& to,
                           bool follow_folds, std::vector<TracedPiece>& found, HalfPiece& half,
                           const std::function<HalfIntegral(const HalfPiece&)>& on_half, SolverStats& stats);

/// The weights of one exponentially fitted trapezoid: ∫ over a panel of length h of E(s)·g(s), with E exponential
/// and g linear between the panel's ends, is h·(f_a·A(x) + f_b·B(x)), where f = E·g at the two ends and
/// x = ln(E_a/E_b) (for the transmittance e^{−σ t}: x = σ·(t_b − t_a)). B(x) = (eˣ − 1 − x)/x² and A(x) = B(−x);
/// both are ½ at x = 0 (the plain trapezoid). Series below |x| = 0.5, so the f32 twin (root_curve.glsl) keeps its
/// digits; |x| is clamped at 40 (a panel whose transmittance falls by e⁻⁴⁰ contributes nothing either way).
double fitted_panel_weight(double x);

/// ∫ value dt from nodes[0].t to t_end (|dt|: always ≥ 0 for values ≥ 0), by the rule matching the end:
/// trapezoids in t to a segment end; trapezoids plus the last node's value held to an edge end; and, to a
/// vanished end, trapezoids in u = √|t_end − t| on g = 2u·value (the fold's |t − t_f|^(−1/2) is finite in u),
/// with g at u = 0 extrapolated linearly from the last two nodes (clamped at 0). `stride` 2 uses every other node
/// (with the first and last kept): the difference of the two is the error estimate the renderer reports.
/// `sigma` (per channel) is the rate of the transmittance e^{−σ t} inside `value`: every panel is then an
/// exponentially fitted trapezoid (fitted_panel_weight), exact for e^{−σ t} times a linear function, and the
/// value held to an edge decays by e^{−σ t}. Plain trapezoids, with σ = 0, overestimate the convex e^{−σ t}: by
/// (σh)²/12 per panel, +1.1% on the flat slab's image, whose pieces have 2–3 nodes each.
glm::dvec3 integrate_half_piece(const std::vector<double>& t, const std::vector<glm::dvec3>& value, double t_end,
                                PieceEnd end, int stride = 1, const glm::dvec3& sigma = glm::dvec3(0.0));

/// The renderer's rule: integrate_half_piece with Richardson's correction I + (I − I₂)/3 (I₂: every other node),
/// which removes the trapezoids' O(h²) error — one-signed near folds, where the integrand is convex — clamped at 0
/// where a jump (visibility) makes it overshoot. `error` (optional) receives |I − I₂|, an upper estimate of the
/// uncorrected rule's error (the corrected one's is smaller).
glm::dvec3 integrate_half_piece_corrected(const std::vector<double>& t, const std::vector<glm::dvec3>& value,
                                          double t_end, PieceEnd end, glm::dvec3* error = nullptr,
                                          const glm::dvec3& sigma = glm::dvec3(0.0));

/// ∫ value dt over a whole piece, from its nodes in ascending t (`t`, `value`) and its ends t_min < t_max with their
/// kinds: split at the node nearest the middle of the nodes' range, each side integrated towards its end by
/// integrate_half_piece_corrected (errors summed into `error`). Unlike the sum of the two halves traced from an
/// entry root, the rule does not depend on where the piece was entered: an entry next to a fold end would start a
/// trapezoid on the fold's |t − t_f|^(−1/2) peak (a seed 2·10⁻⁶ from one made a piece about 7× its value).
glm::dvec3 integrate_piece_corrected(const std::vector<double>& t, const std::vector<glm::dvec3>& value, double t_min,
                                     PieceEnd end_lo, double t_max, PieceEnd end_hi, glm::dvec3* error = nullptr,
                                     const glm::dvec3& sigma = glm::dvec3(0.0));

}  // namespace snell::solver
