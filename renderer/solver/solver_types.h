// The refraction-connection solver's inputs, outputs, options, counters and tolerances (double precision).
//
// Conventions are those of core/optics.h and method.md §1: N outward, w_v from P towards the receiver V inside,
// w_l from P towards the light L outside, eta = int_ior / ext_ior, sigma = sgn(eta − 1).
#pragma once

#include "shared/layouts.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <string>

namespace snell::solver {

/// One valid refraction path V–P–L through one boundary triangle.
struct Connection {
    glm::dvec3 p{0.0};         ///< boundary point P (world)
    glm::dvec3 w_v{0.0};       ///< unit, from P to V (also the light's propagation direction at V)
    glm::dvec3 w_l{0.0};       ///< unit, from P to L (the fixed ω_L of a light at infinity)
    glm::dvec3 n_s{0.0};       ///< unit outward shading normal at P
    glm::dvec3 n_g{0.0};       ///< unit outward geometric normal of the triangle
    glm::dvec2 uv{0.0};        ///< barycentrics of p in the triangle (the seed for following the root)
    double d_v = 0, d_l = 0;   ///< |V − P|, |L − P| (infinite for a light at infinity)
    double cos_l = 0;          ///< w_l·n_s > 0 (outside)
    double cos_v = 0;          ///< −w_v·n_s > 0 (inside)
    double transmittance = 0;  ///< 1 − F_r (shading normal)
    double D = 0;              ///< effective-distance term: irradiance at V is T·eta²·I / D (method.md §8.1); for a
                   ///< light at infinity the dimensionless D∞ = lim D/d_L², irradiance T·eta²·E / D∞ (§8.4)
    uint32_t triangle = 0;  ///< index into the boundary's solver triangles
    uint32_t scene_triangle = 0;
    bool certified = true;  ///< false when the guaranteed oracle hit its depth cap (method.md §5.1)
    bool flat = true;       ///< solved by 1-D Newton (flat triangle)
};

enum class Oracle : uint32_t { heuristic = 0, guaranteed = 1 };

/// Switches for the ablations of W09's component study and method.md §6 (all conservative when on).
struct SolverOptions {
    bool use_tree = true;        ///< position–normal tree; off: test every triangle (W09 "no hierarchy")
    bool cull_sidedness = true;  ///< plane sidedness (triangles) and cone sidedness (nodes), §6.2
    bool cull_critical = true;   ///< critical-angle cone, §6.3
    bool cull_spindle = true;    ///< spindle capsule / exact sphere test, §6.4
    bool cull_hcone = true;      ///< half-vector cone ("interval") test, §6.5
    bool cull_spot = true;       ///< a spot light's outer cone (cull_spot_cone; both back ends, images identical)
    Oracle oracle = Oracle::heuristic;
    /// D_H and κ_H (§5.2): shared/layouts.h's SNELL_HEURISTIC_DEPTH (the spec's 4 tuned to 3: recall 100% on every
    /// test set, half the cost on coarse curved meshes, within the GPU loop budget) and SNELL_HEURISTIC_KAPPA (the
    /// spec's 0.5 tuned to 0.25 against the guaranteed oracle and exhaustive search, see triangle_solve.cpp), the
    /// values the GLSL solver is compiled with.
    int heuristic_depth = SNELL_HEURISTIC_DEPTH;
    double heuristic_kappa = SNELL_HEURISTIC_KAPPA;
    int guaranteed_depth = 8;  ///< D_K (§1.6)
    double d_eff_min = 0.0;    ///< effective-distance clamp (§8.6); 0 = off. Point lights only: a beam from a
                               ///< light at infinity has no distance to clamp (its connections are never clamped)
};

/// Counters (summed over queries; per-thread copies are merged).
struct SolverStats {
    uint64_t queries = 0;
    uint64_t nodes_visited = 0;
    uint64_t nodes_culled[4] = {0, 0, 0, 0};  ///< by sidedness, critical, spindle, hcone
    uint64_t stack_overflows = 0;
    uint64_t triangles_tested = 0;                ///< triangles reaching the per-triangle tests
    uint64_t triangles_culled[4] = {0, 0, 0, 0};  ///< by plane sidedness, hcone, spindle, critical
    uint64_t spot_culled = 0;                     ///< nodes and triangles outside a spot light's cone (cull_spot_cone)
    uint64_t triangles_solved = 0;
    uint64_t triangles_excluded = 0;  ///< of those solved, proven root-free before any oracle (root_exclusion.h)
    uint64_t newton_1d_iterations = 0;
    uint64_t gauss_newton_runs = 0;
    uint64_t gauss_newton_iterations = 0;
    uint64_t gauss_newton_failures = 0;
    uint64_t subdivisions = 0;
    uint64_t subtriangles_excluded = 0;  ///< children of a split proven root-free before their oracle test
    uint64_t krawczyk_tests = 0;
    uint64_t uncertified_roots = 0;
    uint64_t roots = 0;
    uint64_t duplicates_merged = 0;
    uint64_t rejected_sidedness = 0;  ///< converged but failed S1–S5 or the mirror-root test
    uint64_t clamped = 0;             ///< contributions whose D was clamped (§8.6)
    uint64_t root_overflows = 0;
    uint64_t pieces_traced = 0;             ///< half pieces followed along an eye segment (root_curve.h)
    uint64_t piece_nodes = 0;               ///< nodes beyond the anchors on those half pieces
    uint64_t pieces_shared = 0;             ///< roots found at an anchor on a piece already followed
    uint64_t piece_crossings = 0;           ///< times a followed root went on into a neighbouring triangle
    uint64_t fold_partners = 0;             ///< pieces reached through a fold from a piece that vanished there
    uint64_t chains_cut = 0;                ///< fold partners left out: their chain was full (must be 0, a bias)
    uint64_t piece_ends[4] = {0, 0, 0, 0};  ///< by PieceEnd: segment, edge, vanished, budget
    uint64_t curve_nodes = 0;               ///< tree nodes the curve search tested (curve_search.h)
    uint64_t curve_triangles = 0;           ///< triangles whose refracted beam can reach the segment
    uint64_t curve_seeds = 0;               ///< roots on edge crossings of the root curve it returned
    uint64_t curve_retraced = 0;            ///< pieces the search traced twice (one credited: same_piece)
    uint64_t curve_pieces = 0;              ///< pieces followed from those seeds (credited with probability 1)

    void merge(const SolverStats& o);
};

/// Tolerances of method.md §1.6 (f64 column). S is the scene scale (boundary bounding-box diagonal).
namespace tol {
inline constexpr double newton_1d = 1e-12;       ///< τ_1D: |f| below which 1-D Newton stops (f is a sine difference)
inline constexpr int newton_1d_iterations = 16;  ///< K_1D: covers the measured maximum of 12 (§3.4)
inline constexpr double gauss_newton = 1e-10;    ///< τ_F: |H + σN_s| at an accepted root
inline constexpr int gauss_newton_iterations = 20;  ///< K_GN
inline constexpr double step_clamp = 0.5;           ///< s_max in sub-triangle barycentric units
inline constexpr int backtracking = 8;              ///< K_bt halvings
inline constexpr double singular = 1e-14;           ///< ε_det: JᵀJ singular if det < ε_det·trace²
inline constexpr double length_rel = 1e-9;          ///< ε_len / S: smallest allowed d_V, d_L, h_V, h_L
inline constexpr double sliver = 1e-12;             ///< ε_area: |e1×e2| < ε_area(|e1|² + |e2|²) is skipped
inline constexpr double angle = 1e-9;               ///< ε_ang: slack on every angular cull threshold (rad)
inline constexpr double index_matched = 1e-6;       ///< ε_η: straight-line connections below this |η − 1|
inline constexpr double flat_normal_angle = 1e-6;   ///< rad: a triangle is flat (1-D Newton) when every vertex normal
                                                    ///< lies this close to its geometric normal (method.md §7.1)
inline constexpr double small_vector = 1e-12;       ///< GN fails if |Ñ| or |h̃| drops below this
inline constexpr double grazing = 1e-9;             ///< c_L below which a connection carries nothing (§8.5)
}  // namespace tol

}  // namespace snell::solver
