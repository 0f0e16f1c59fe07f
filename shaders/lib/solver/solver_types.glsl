// The GPU solver's connection record, its f32 tolerances (method.md §1.6, f32 column) and the loop-budget accounting:
// GLSL twin of renderer/solver/solver_types.h. Conventions are those of core/optics.h: N outward, w_v from P to
// the receiver V inside, w_l from P to the light L outside, η = int_ior / ext_ior, σ = sgn(η − 1).
//
// The including shader declares, before including any lib/solver file: the buffers pn_nodes[], solver_tris[],
// media[], counters[] (shared/layouts.h bindings), `uint g_loop` and `bool loop_budget_left()`.
#ifndef SNELL_SOLVER_TYPES_GLSL
#define SNELL_SOLVER_TYPES_GLSL

/// 1 in the pipelines compiled with f64 root confirmation (shaders/CMakeLists.txt VARIANTS: render_f64,
/// parity_solver_f64), 0 otherwise; GLSL gives an undefined macro no value in #if.
#ifndef SNELL_F64
#define SNELL_F64 0
#endif

// Connections kept per query: SNELL_MAX_CONNECTIONS of shared/layouts.h (16, as on the CPU: one constant for both).
// More are counted in counters[SNELL_COUNTER_ROOT_OVERFLOW].

/// One valid refraction path V–P–L through one boundary triangle (twin of solver::Connection).
struct Connection {
    vec3 p;               ///< boundary point P (world)
    vec3 w_v;             ///< unit, from P to V (also the light's propagation direction at V)
    vec3 w_l;             ///< unit, from P to L
    vec3 n_s;             ///< unit outward shading normal at P
    vec3 n_g;             ///< unit outward geometric normal of the triangle
    float d_v, d_l;       ///< |V − P|, |L − P|
    float cos_l;          ///< w_l·n_s > 0 (outside)
    float cos_v;          ///< −w_v·n_s > 0 (inside)
    float transmittance;  ///< 1 − F_r (shading normal)
    float D;              ///< effective-distance term: irradiance at V is T·η²·I / D (method.md §8.1)
    bool is_flat;         ///< solved by 1-D Newton (flat triangle); C++ `flat` (a reserved word in GLSL)
    uint triangle;        ///< index into solver_tris[] (global, i.e. offset by the medium's first triangle)
    uint scene_triangle;  ///< index into the scene's triangles
};

// Tolerances of method.md §1.6, f32 column. Each is sized for single precision, where one rounding of a unit
// vector is ε_32 = 2^-23 ≈ 1.2e-7 (the f64 values of solver_types.h are 1e5–1e6 times smaller).
const float k_float_epsilon = 1.1920929e-7;
/// τ_1D: 1-D Newton stops at |f| below this. f is a difference of two sines (|f| ≤ η + 1) whose f32 evaluation
/// is noisy at a few ulps of 1, i.e. ~5e-7; 1e-6 sits just above that noise.
const float tol_newton_1d = 1e-6;
/// K_1D: iteration cap; covers the measured maximum of 12 at 1e-12 (method.md §3.4), far more than f32 needs.
const int tol_newton_1d_iterations = 16;
/// τ_F: |H + σN_s| at an accepted root. H and N_s are unit vectors rounded to ~1e-7 each, and H divides by
/// |h̃| ≥ |η − 1|, so ~1e-6 is the f32 noise floor at η = 1.5; 1e-5 leaves a factor 10 (the same as SMS's 1e-5).
const float tol_gauss_newton = 1e-5;
/// K_GN: Gauss–Newton iteration cap (the measured maximum from the straight-line seed is 12, method.md §4.5).
const int tol_gauss_newton_iterations = 20;
/// s_max: GN step clamp in barycentric units of the current sub-triangle (§4.4).
const float tol_step_clamp = 0.5;
/// K_bt: backtracking halvings per GN step (§4.4).
const int tol_backtracking = 8;
/// ε_det: JᵀJ is singular when det < ε_det·trace². det = ac − b² cancels to ~ε_32·ac, so below 1e-7·trace² the
/// computed determinant is rounding noise.
const float tol_singular = 1e-7;
/// ε_len / S: smallest allowed d_V, d_L, h_V, h_L relative to the boundary's scale S. An f32 position carries
/// ~6e-8·|P| of rounding, so a leg shorter than 1e-5·S has no reliable direction.
const float tol_length_rel = 1e-5;
/// ε_area: |e1×e2| < ε_area(|e1|² + |e2|²) marks a sliver. The flag itself is computed on the host in f64 (with
/// the CPU's 1e-12, so both back ends skip the same triangles and the ownership bits agree); gpu::SolverData
/// counts the triangles this f32 threshold would add (none in the committed assets).
const float tol_sliver = 1e-7;
/// ε_ang: slack on every angular cull threshold (rad; compared on cosines, which are 1-Lipschitz). It covers the
/// f32 rounding of the centres, axes, cosines and dot products the culls use (~1e-7 each) by a factor ~100.
const float tol_angle = 1e-5;
/// ε_η: straight-line connections below this |η − 1| (§10). Below it h̃ = η w_v + w_l has |h̃| ≥ |η − 1| < 1e-4,
/// and H = h̃/|h̃| would amplify the ~1e-7 rounding of w_v, w_l by 1e4, above τ_F.
const float tol_index_matched = 1e-4;
/// Gauss–Newton fails where |Ñ| or |h̃| drops below this (§4.4, f32).
const float tol_small_vector = 1e-6;
/// c_L below which a connection carries nothing: at grazing T → 0 and D → ∞ (§8.5, f32).
const float tol_grazing = 1e-6;

// The heuristic oracle's D_H and κ_H and the fold margin: SNELL_HEURISTIC_DEPTH, SNELL_HEURISTIC_KAPPA and
// SNELL_FOLD_MARGIN of shared/layouts.h, one value for both solvers (fixed at compile time here).

/// Per-invocation solver counters, flushed to counters[] once per query by find_connections (one atomic each
/// instead of one per event).
uint g_solver_nodes = 0u;          ///< tree nodes visited
uint g_solver_triangles = 0u;      ///< triangles reaching the per-triangle tests
uint g_solver_newton = 0u;         ///< 1-D Newton plus Gauss–Newton iterations
uint g_solver_stack_overflows = 0u;
uint g_solver_root_overflows = 0u;
uint g_solver_clamped = 0u;
uint g_solver_ghosts = 0u;          ///< f32 roots the f64 confirmation rejected (triangle_solve.glsl)
bool g_solver_budget_hit = false;  ///< this invocation already counted its budget hit

// Loop accounting. lavapipe (Mesa 22.3.6) runs 8 invocations as one SIMD instruction stream with masks, and its limit
// counts the loop iterations of that stream. Measured with a probe loop after the code (tests/parity):
//  * a loop that runs m iterations costs m + 1: the final, all-masked pass through the body is executed too;
//  * a loop whose lanes are all masked off (an untaken branch, an early return, a `continue` before it) still costs
//    one pass, and so does every loop nested in it: each loop SITE that control reaches costs at least 1;
//  * fully unrolled loops cost nothing (they are not loops any more).
// One masked pass of a loop site holding N nested sites therefore costs 1 + N. So every iteration adds 1 + the number
// of loop sites its body holds (after inlining) — which also pays the masked final pass of each nested loop — and
// code entered from outside any counted loop pays one pass of its sites up front (solver_loop_sites). For one
// invocation this is an upper bound of lavapipe's count (checked on every parity receiver); a SIMD group of 8 shares
// one limit, so render.comp keeps the group's count too (loop_count: one elected lane adds each counted pass) and
// checks the budget against it on lavapipe; its audit (SNELL_LOOP_AUDIT=1) measures the driver's count against it.

/// Where code with `sites` loop sites is entered from outside any counted loop: one pass of each.
void solver_loop_sites(uint sites) { loop_count(sites); }

/// One iteration of any solver loop (with its nested site count): false, and the invocation counted once in
/// SNELL_COUNTER_BUDGET_HITS, when the budget is gone, so every loop stops itself before lavapipe truncates it
/// silently (docs/platform.md).
bool solver_loop_tick(uint nested_sites) {
    if (!loop_budget_left()) {
        if (!g_solver_budget_hit) {
            g_solver_budget_hit = true;
            atomicAdd(counters[SNELL_COUNTER_BUDGET_HITS], 1u);
        }
        return false;
    }
    loop_count(1u + nested_sites);
    return true;
}

#endif
