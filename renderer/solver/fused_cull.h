// The traversal's fast path for the culling tests of cull.h (method.md §6): the same tests and thresholds, fused per
// node and per triangle so that the sphere view and the per-query limits are computed once, the cheap tests run
// before the ones that need square roots, and everything inlines into the traversal. A test culls here exactly when
// its cull.h twin does, up to the rounding of a reordered product (far inside the ε_ang slack both carry);
// tests/solver/fused_cull_test.cpp holds them to that on random inputs. cull.h stays the reference (and the GPU
// parity tests' subject).
#pragma once

#include "core/math.h"
#include "solver/boundary_mesh.h"
#include "solver/cull.h"
#include "solver/solver_types.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace snell::solver {

/// An angle in [0, π] as its cosine and sine; `full` marks a sum that reached past π (no comparison can cull).
struct CosSin {
    double c = 1, s = 0;
    bool full = false;
};

/// θa + θb by the addition formulas (cull.cpp's operator+).
inline CosSin operator+(const CosSin& a, const CosSin& b) {
    if (a.full || b.full || b.c < -a.c) return {-1, 0, true};
    return {a.c * b.c - a.s * b.s, std::max(0.0, a.s * b.c + a.c * b.s), false};
}

/// angle(x, y) > limit + ε_ang, given dot = x·y of unit vectors (cull.cpp's angle_exceeds).
inline bool angle_exceeds(double dot, const CosSin& limit) { return !limit.full && dot < limit.c - tol::angle; }

/// Which test culled (the order the fused tests run in; connect.cpp maps them onto SolverStats' counters).
enum class Culled { none = 0, sidedness, critical, spindle, hcone, plane };

/// Per-query constants of the fused tests.
struct FusedCull {
    glm::dvec3 v{0.0}, l{0.0}, seg{0.0};  ///< V, L, L − V
    double inv_seg2 = 0;                   ///< 1/|L − V|²
    double capsule = 0;                    ///< ρ_max + ε_ang·ℓ: the spindle capsule's radius with its slack
    double eta = 1.5, sigma = 1;
    CosSin v_max, l_max;                   ///< θ_V,max and θ_L,max (§1.4)
    CosSin delta;                          ///< δ_max = acos κ
    const CullFrame* frame = nullptr;      ///< for the exact spindle test (triangles)
    bool sidedness = true, critical = true, spindle = true, hcone = true;  ///< SolverOptions' ablation switches
};

inline FusedCull make_fused_cull(const CullFrame& f, const SolverOptions& o) {
    FusedCull k;
    k.v = f.v, k.l = f.l, k.seg = f.l - f.v;
    const double len2 = glm::dot(k.seg, k.seg);
    k.inv_seg2 = len2 > 0 ? 1.0 / len2 : 0.0;
    k.capsule = f.rho_max + tol::angle * std::max(f.ell, 1e-300);
    k.eta = f.eta, k.sigma = f.sigma;
    const double sv = std::min(1.0, 1.0 / f.eta), sl = std::min(1.0, f.eta);
    k.v_max = {std::sqrt(1 - sv * sv), sv, false};
    k.l_max = {std::sqrt(1 - sl * sl), sl, false};
    k.delta = {f.kappa, std::sqrt(std::max(0.0, 1 - f.kappa * f.kappa)), false};
    k.frame = &f;
    k.sidedness = o.cull_sidedness, k.critical = o.cull_critical, k.spindle = o.cull_spindle, k.hcone = o.cull_hcone;
    return k;
}

/// The sphere view of §6.1 (view_sphere) with one reciprocal per leg instead of four divisions.
struct FusedView {
    bool contains = false;
    glm::dvec3 v_hat{0.0}, l_hat{0.0};
    CosSin theta_v, theta_l;
};

inline FusedView fused_view(const FusedCull& k, const glm::dvec3& center, double radius) {
    FusedView s;
    const glm::dvec3 dv = k.v - center, dl = k.l - center;
    const double lv2 = glm::dot(dv, dv), ll2 = glm::dot(dl, dl), r2 = radius * radius;
    if (lv2 <= r2 || ll2 <= r2) {
        s.contains = true;
        return s;
    }
    const double inv_v = 1.0 / std::sqrt(lv2), inv_l = 1.0 / std::sqrt(ll2);
    s.v_hat = dv * inv_v, s.l_hat = dl * inv_l;
    const double sin_v = radius * inv_v, sin_l = radius * inv_l;
    s.theta_v = {std::sqrt(std::max(0.0, 1 - sin_v * sin_v)), sin_v, false};
    s.theta_l = {std::sqrt(std::max(0.0, 1 - sin_l * sin_l)), sin_l, false};
    return s;
}

/// The spindle capsule (cull_spindle_node's first half): the centre more than r + ρ_max (+ slack) from segment VL.
inline bool fused_capsule_culls(const FusedCull& k, const glm::dvec3& center, double radius) {
    const glm::dvec3 d = center - k.v;
    const double t = std::clamp(glm::dot(d, k.seg) * k.inv_seg2, 0.0, 1.0);
    const glm::dvec3 off = d - t * k.seg;
    const double reach = radius + k.capsule;
    return glm::dot(off, off) > reach * reach;
}

/// The H-cone test (cull_half_vector_cone) on a view that does not contain V or L.
inline bool fused_hcone_culls(const FusedCull& k, const FusedView& s, const NormalCone& cone) {
    const glm::dvec3 c_h = k.eta * s.v_hat + s.l_hat;
    const double r_h = 2 * k.eta * std::sqrt(0.5 * (1 - s.theta_v.c)) + 2 * std::sqrt(0.5 * (1 - s.theta_l.c));
    const double len = std::sqrt(glm::dot(c_h, c_h));
    if (len <= r_h) return false;
    const double sin_h = r_h / len;
    const CosSin limit = CosSin{std::sqrt(std::max(0.0, 1 - sin_h * sin_h)), sin_h, false} + CosSin{cone.cos_angle, cone.sin_angle, false};
    return angle_exceeds(-k.sigma * glm::dot(c_h, cone.axis) / len, limit);
}

/// Every node test of §6.6 (node_survives' cone sidedness, critical angle, spindle, H-cone), fused. Not for
/// index-matched boundaries (their zero-width spindle stays in connect.cpp).
inline Culled cull_node_fused(const FusedCull& k, const glm::dvec3& center, double radius, const NormalCone& cone) {
    // No view needed: the spindle's capsule first.
    if (k.spindle && fused_capsule_culls(k, center, radius)) return Culled::spindle;
    const FusedView s = fused_view(k, center, radius);
    if (s.contains) return Culled::none;
    const bool any_normal = cone.angle >= k_pi;
    const CosSin phi{cone.cos_angle, cone.sin_angle, false};
    const double dot_l = glm::dot(s.l_hat, cone.axis), dot_v = -glm::dot(s.v_hat, cone.axis);
    if (k.sidedness && !any_normal) {
        // π/2 + φ: cos = −sin φ, sin = cos φ; past π when φ > π/2.
        const CosSin base = cone.cos_angle < 0 ? CosSin{-1, 0, true} : CosSin{-cone.sin_angle, cone.cos_angle, false};
        if (angle_exceeds(dot_l, base + s.theta_l) || angle_exceeds(dot_v, base + s.theta_v)) return Culled::sidedness;
    }
    if (k.critical && !any_normal) {
        if (angle_exceeds(dot_v, k.v_max + phi + s.theta_v) || angle_exceeds(dot_l, k.l_max + phi + s.theta_l))
            return Culled::critical;
    }
    if (k.spindle && angle_exceeds(-glm::dot(s.v_hat, s.l_hat), k.delta + s.theta_v + s.theta_l)) return Culled::spindle;
    if (k.hcone && !any_normal && fused_hcone_culls(k, s, cone)) return Culled::hcone;
    return Culled::none;
}

/// The per-triangle tests (triangle_survives: plane sidedness, H-cone, exact spindle, critical angle), fused; the
/// critical-angle cone (multiplications only) now runs before the H-cone and the exact spindle.
inline Culled cull_triangle_fused(const FusedCull& k, const SolverTriangle& t) {
    if (k.sidedness && !(glm::dot(k.l - t.p0, t.ng) > 0 && glm::dot(k.v - t.p0, t.ng) < 0)) return Culled::plane;
    const FusedView s = fused_view(k, t.center, t.radius);
    if (!s.contains && t.cone.angle < k_pi) {
        if (k.critical) {
            const CosSin phi{t.cone.cos_angle, t.cone.sin_angle, false};
            if (angle_exceeds(-glm::dot(s.v_hat, t.cone.axis), k.v_max + phi + s.theta_v) ||
                angle_exceeds(glm::dot(s.l_hat, t.cone.axis), k.l_max + phi + s.theta_l))
                return Culled::critical;
        }
        if (k.hcone && fused_hcone_culls(k, s, t.cone)) return Culled::hcone;
    }
    if (k.spindle && cull_spindle_exact(*k.frame, t.center, t.radius)) return Culled::spindle;
    return Culled::none;
}

} // namespace snell::solver
