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
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
enum class Culled { none = 0, sidedness, critical, spindle, hcone, plane, spot };  ///< spot: connect.cpp's spot cone

/// Per-query constants of the fused tests.
struct FusedCull {
    glm::dvec3 v{0.0}, l{0.0}, seg{0.0};  ///< V, L, L − V
    double inv_seg2 = 0;                  ///< 1/|L − V|²
    double capsule = 0;                   ///< ρ_max + ε_ang·ℓ: the spindle capsule's radius with its slack
    double eta = 1.5, sigma = 1;
    CosSin v_max, l_max;                                                   ///< θ_V,max and θ_L,max (§1.4)
    CosSin delta;                                                          ///< δ_max = acos κ
    const CullFrame* frame = nullptr;                                      ///< for the exact spindle test (triangles)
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
    double dist_v = 0, dist_l = 0;  ///< |V − C|, |L − C| (set also when `contains`)
};

inline FusedView fused_view(const FusedCull& k, const glm::dvec3& center, double radius) {
    FusedView s;
    const glm::dvec3 dv = k.v - center, dl = k.l - center;
    const double lv2 = glm::dot(dv, dv), ll2 = glm::dot(dl, dl), r2 = radius * radius;
    s.dist_v = std::sqrt(lv2), s.dist_l = std::sqrt(ll2);
    if (lv2 <= r2 || ll2 <= r2) {
        s.contains = true;
        return s;
    }
    const double inv_v = 1.0 / s.dist_v, inv_l = 1.0 / s.dist_l;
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

/// The H-cone test (cull_half_vector_cone) on a view that does not contain V or L, with one square root where the
/// reference takes four. The ball radius r_H = 2η sin(θ_V/2) + 2 sin(θ_L/2) is bounded from above without roots:
/// 2 sin(θ/2) = sin θ / cos(θ/2), and 1/cos(θ/2) = (2/(1 + cos θ))^½ is convex in cos θ, so on [0, 1] (a sphere
/// seen from outside has θ ≤ 90°) it lies under its chord 1 + (√2 − 1)(1 − cos θ): at most 0.06·θ² relative too
/// large, so the test culls a hair less than the reference, never more. angle(c_H, −σa) > θ_H + φ + ε_ang is
/// compared times |c_H| (sin θ_H = r_H/|c_H|, |c_H| cos θ_H = (|c_H|² − r_H²)^½), with ε_ang·|c_H| ≤ ε_ang(η + 1).
inline bool fused_hcone_culls(const FusedCull& k, const FusedView& s, const NormalCone& cone) {
    constexpr double chord = 0.41421356237309515;  // √2 − 1, rounded up
    const glm::dvec3 c_h = k.eta * s.v_hat + s.l_hat;
    const double r_h =
        (k.eta * s.theta_v.s * (1 + chord * (1 - s.theta_v.c)) + s.theta_l.s * (1 + chord * (1 - s.theta_l.c))) *
        (1 + 4e-16);
    const double len2 = glm::dot(c_h, c_h), r_h2 = r_h * r_h;
    if (len2 <= r_h2) return false;
    const double len_cos_h = std::sqrt(len2 - r_h2);  // |c_H| cos θ_H
    // θ_H + φ past π (cos φ < −cos θ_H, both sides times |c_H|): nothing can be culled.
    if (cone.cos_angle < 0 && cone.cos_angle * cone.cos_angle * len2 > len_cos_h * len_cos_h) return false;
    const double limit = len_cos_h * cone.cos_angle - r_h * cone.sin_angle;  // |c_H| cos(θ_H + φ)
    return -k.sigma * glm::dot(c_h, cone.axis) < limit - tol::angle * (k.eta + 1);
}

/// Plane sidedness for a whole node (S3/S4 of every triangle in it, method.md §2.2), from its geometric-normal slab:
/// for any vertex P and facet normal N_g of the node, (L − P)·N_g ≤ a·L − lo + |L − P|·|N_g − a|, with
/// |L − P| ≤ |L − C| + r. When that bound is ≤ 0 no triangle has L in front of its plane (likewise V behind it), so
/// none can hold a root: exact for a planar cluster (the Pool's walls and floor, which the cone test of §6.2 keeps
/// because their long slivers' spheres are wide), and never more than the per-triangle plane test culls.
inline bool fused_slab_culls(const FusedCull& k, const PnNode& n, const FusedView& s) {
    if (n.plane_spread < 0) return false;
    const double al = glm::dot(n.plane_axis, k.l), av = glm::dot(n.plane_axis, k.v);
    // ε_ang on the chord, and rounding of the dot products relative to their size.
    const double slack_l =
        (s.dist_l + n.radius) * (n.plane_spread + tol::angle) + 1e-15 * (std::abs(al) + std::abs(n.plane_lo));
    const double slack_v =
        (s.dist_v + n.radius) * (n.plane_spread + tol::angle) + 1e-15 * (std::abs(av) + std::abs(n.plane_hi));
    return al - n.plane_lo + slack_l < 0 || av - n.plane_hi - slack_v > 0;
}

/// Every node test of §6.6 (node_survives' cone sidedness, critical angle, spindle, H-cone) and the slab sidedness
/// above, fused. Not for index-matched boundaries (their zero-width spindle stays in connect.cpp).
inline Culled cull_node_fused(const FusedCull& k, const PnNode& n) {
    const glm::dvec3& center = n.center;
    const double radius = n.radius;
    const NormalCone& cone = n.cone;
    // No view needed: the spindle's capsule first.
    if (k.spindle && fused_capsule_culls(k, center, radius)) return Culled::spindle;
    const FusedView s = fused_view(k, center, radius);
    // The slab needs only the distances, so it runs even where V or L lies inside the sphere (the Pool's wall fans:
    // slivers 1.2 long whose spheres hold most receivers near the wall).
    if (k.sidedness && fused_slab_culls(k, n, s)) return Culled::sidedness;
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
    if (k.spindle && angle_exceeds(-glm::dot(s.v_hat, s.l_hat), k.delta + s.theta_v + s.theta_l))
        return Culled::spindle;
    if (k.hcone && !any_normal && fused_hcone_culls(k, s, cone)) return Culled::hcone;
    return Culled::none;
}

#if defined(__SSE2__)
/// cull_node_fused2's last step: each lane's verdict from the masks of its tests (all ones where a test culls),
/// combined in cull_node_fused's order and each test only where cull_node_fused runs it: the capsule and the slab
/// everywhere, the cone tests on lanes whose sphere contains neither V nor L (`contains`), and those that need a
/// normal cone (sidedness, critical, H-cone) only where that cone is narrower than the whole sphere (angle < π).
inline void fused2_verdicts(const FusedCull& k, const PnNode& a, const PnNode& b, __m128d contains, __m128d capsule,
                            __m128d slab, __m128d side, __m128d crit, __m128d spin, __m128d hc, Culled out[2]) {
    const __m128d zero = _mm_setzero_pd();
    const __m128d any_normal = _mm_cmpge_pd(_mm_set_pd(b.cone.angle, a.cone.angle), _mm_set1_pd(k_pi));
    const __m128d cones = _mm_andnot_pd(contains, _mm_cmpeq_pd(zero, zero));  // lanes whose cone tests may cull
    const __m128d with_normal = _mm_andnot_pd(any_normal, cones);
    const int m_capsule = k.spindle ? _mm_movemask_pd(capsule) : 0;
    const int m_slab = k.sidedness ? _mm_movemask_pd(slab) : 0;
    const int m_side = k.sidedness ? _mm_movemask_pd(_mm_and_pd(side, with_normal)) : 0;
    const int m_crit = k.critical ? _mm_movemask_pd(_mm_and_pd(crit, with_normal)) : 0;
    const int m_spin = k.spindle ? _mm_movemask_pd(_mm_and_pd(spin, cones)) : 0;
    const int m_hc = k.hcone ? _mm_movemask_pd(_mm_and_pd(hc, with_normal)) : 0;
    for (int i = 0; i < 2; ++i) {
        const int bit = 1 << i;
        out[i] = (m_capsule & bit) ? Culled::spindle
                 : (m_slab & bit)  ? Culled::sidedness
                 : (m_side & bit)  ? Culled::sidedness
                 : (m_crit & bit)  ? Culled::critical
                 : (m_spin & bit)  ? Culled::spindle
                 : (m_hc & bit)    ? Culled::hcone
                                   : Culled::none;
    }
}
#endif

/// cull_node_fused on two nodes at once, one per SSE2 lane (x86-64 always has SSE2; elsewhere the scalar test per
/// node). Every lane runs every test, without branches (they would mispredict on culling decisions anyway), and
/// combines them in cull_node_fused's order. The operations are the scalar ones in the same order, IEEE-rounded
/// the same, so each lane's verdict is the scalar verdict bit for bit (tests/solver/fused_cull_test.cpp). Two
/// children for the price of about one node's square roots and divisions, whose latency bounds this test.
inline void cull_node_fused2(const FusedCull& k, const PnNode& a, const PnNode& b, Culled out[2]) {
#if defined(__SSE2__)
    auto pair = [](double x, double y) { return _mm_set_pd(y, x); };  // lane 0 = a, lane 1 = b
    auto dot3 = [](__m128d ax, __m128d ay, __m128d az, __m128d bx, __m128d by, __m128d bz) {
        return _mm_add_pd(_mm_add_pd(_mm_mul_pd(ax, bx), _mm_mul_pd(ay, by)), _mm_mul_pd(az, bz));
    };
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), eps = _mm_set1_pd(tol::angle);
    const __m128d cx = pair(a.center.x, b.center.x), cy = pair(a.center.y, b.center.y),
                  cz = pair(a.center.z, b.center.z);
    const __m128d r = pair(a.radius, b.radius);
    const __m128d ax = pair(a.cone.axis.x, b.cone.axis.x), ay = pair(a.cone.axis.y, b.cone.axis.y),
                  az = pair(a.cone.axis.z, b.cone.axis.z);
    const __m128d cphi = pair(a.cone.cos_angle, b.cone.cos_angle), sphi = pair(a.cone.sin_angle, b.cone.sin_angle);
    const __m128d vx = _mm_set1_pd(k.v.x), vy = _mm_set1_pd(k.v.y), vz = _mm_set1_pd(k.v.z);
    const __m128d lx = _mm_set1_pd(k.l.x), ly = _mm_set1_pd(k.l.y), lz = _mm_set1_pd(k.l.z);
    const __m128d sx = _mm_set1_pd(k.seg.x), sy = _mm_set1_pd(k.seg.y), sz = _mm_set1_pd(k.seg.z);
    // The spindle's capsule (fused_capsule_culls).
    const __m128d dx = _mm_sub_pd(cx, vx), dy = _mm_sub_pd(cy, vy), dz = _mm_sub_pd(cz, vz);
    const __m128d t =
        _mm_min_pd(_mm_max_pd(_mm_mul_pd(dot3(dx, dy, dz, sx, sy, sz), _mm_set1_pd(k.inv_seg2)), zero), one);
    const __m128d ox = _mm_sub_pd(dx, _mm_mul_pd(t, sx)), oy = _mm_sub_pd(dy, _mm_mul_pd(t, sy)),
                  oz = _mm_sub_pd(dz, _mm_mul_pd(t, sz));
    const __m128d reach = _mm_add_pd(r, _mm_set1_pd(k.capsule));
    const __m128d capsule = _mm_cmpgt_pd(dot3(ox, oy, oz, ox, oy, oz), _mm_mul_pd(reach, reach));
    // The view (fused_view).
    const __m128d dvx = _mm_sub_pd(vx, cx), dvy = _mm_sub_pd(vy, cy), dvz = _mm_sub_pd(vz, cz);
    const __m128d dlx = _mm_sub_pd(lx, cx), dly = _mm_sub_pd(ly, cy), dlz = _mm_sub_pd(lz, cz);
    const __m128d lv2 = dot3(dvx, dvy, dvz, dvx, dvy, dvz), ll2 = dot3(dlx, dly, dlz, dlx, dly, dlz);
    const __m128d r2 = _mm_mul_pd(r, r);
    const __m128d dist_v = _mm_sqrt_pd(lv2), dist_l = _mm_sqrt_pd(ll2);
    const __m128d contains = _mm_or_pd(_mm_cmple_pd(lv2, r2), _mm_cmple_pd(ll2, r2));
    const __m128d inv_v = _mm_div_pd(one, dist_v), inv_l = _mm_div_pd(one, dist_l);
    const __m128d hvx = _mm_mul_pd(dvx, inv_v), hvy = _mm_mul_pd(dvy, inv_v), hvz = _mm_mul_pd(dvz, inv_v);
    const __m128d hlx = _mm_mul_pd(dlx, inv_l), hly = _mm_mul_pd(dly, inv_l), hlz = _mm_mul_pd(dlz, inv_l);
    const __m128d sin_v = _mm_mul_pd(r, inv_v), sin_l = _mm_mul_pd(r, inv_l);
    const __m128d cos_v = _mm_sqrt_pd(_mm_max_pd(_mm_sub_pd(one, _mm_mul_pd(sin_v, sin_v)), zero));
    const __m128d cos_l = _mm_sqrt_pd(_mm_max_pd(_mm_sub_pd(one, _mm_mul_pd(sin_l, sin_l)), zero));
    // The slab (fused_slab_culls), on lanes whose node has one.
    const __m128d px = pair(a.plane_axis.x, b.plane_axis.x), py = pair(a.plane_axis.y, b.plane_axis.y),
                  pz = pair(a.plane_axis.z, b.plane_axis.z);
    const __m128d plo = pair(a.plane_lo, b.plane_lo), phi_ = pair(a.plane_hi, b.plane_hi),
                  spread = pair(a.plane_spread, b.plane_spread);
    const __m128d al = dot3(px, py, pz, lx, ly, lz), av = dot3(px, py, pz, vx, vy, vz);
    const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
    const __m128d spread_eps = _mm_add_pd(spread, eps), tiny = _mm_set1_pd(1e-15);
    const __m128d slack_l =
        _mm_add_pd(_mm_mul_pd(_mm_add_pd(dist_l, r), spread_eps),
                   _mm_mul_pd(tiny, _mm_add_pd(_mm_and_pd(al, abs_mask), _mm_and_pd(plo, abs_mask))));
    const __m128d slack_v =
        _mm_add_pd(_mm_mul_pd(_mm_add_pd(dist_v, r), spread_eps),
                   _mm_mul_pd(tiny, _mm_add_pd(_mm_and_pd(av, abs_mask), _mm_and_pd(phi_, abs_mask))));
    const __m128d slab = _mm_and_pd(_mm_cmpge_pd(spread, zero),
                                    _mm_or_pd(_mm_cmplt_pd(_mm_add_pd(_mm_sub_pd(al, plo), slack_l), zero),
                                              _mm_cmpgt_pd(_mm_sub_pd(_mm_sub_pd(av, phi_), slack_v), zero)));
    // Angle sums (CosSin's operator+) and angle_exceeds, lane-wise; `full` as an all-ones mask.
    struct CS {
        __m128d c, s, full;
    };
    auto add = [&](const CS& p, const CS& q) {
        CS o;
        o.full = _mm_or_pd(_mm_or_pd(p.full, q.full), _mm_cmplt_pd(q.c, _mm_sub_pd(zero, p.c)));
        o.c = _mm_sub_pd(_mm_mul_pd(p.c, q.c), _mm_mul_pd(p.s, q.s));
        o.s = _mm_max_pd(_mm_add_pd(_mm_mul_pd(p.s, q.c), _mm_mul_pd(p.c, q.s)), zero);
        return o;
    };
    auto exceeds = [&](__m128d d, const CS& lim) {
        return _mm_andnot_pd(lim.full, _mm_cmplt_pd(d, _mm_sub_pd(lim.c, eps)));
    };
    auto uniform = [&](const CosSin& x) {
        return CS{_mm_set1_pd(x.c), _mm_set1_pd(x.s), x.full ? _mm_cmpeq_pd(zero, zero) : zero};
    };
    const CS tv{cos_v, sin_v, zero}, tl{cos_l, sin_l, zero}, phi{cphi, sphi, zero};
    const __m128d dot_l = dot3(hlx, hly, hlz, ax, ay, az);
    const __m128d dot_v = _mm_sub_pd(zero, dot3(hvx, hvy, hvz, ax, ay, az));
    const CS base{_mm_sub_pd(zero, sphi), cphi, _mm_cmplt_pd(cphi, zero)};
    const __m128d side = _mm_or_pd(exceeds(dot_l, add(base, tl)), exceeds(dot_v, add(base, tv)));
    const __m128d crit = _mm_or_pd(exceeds(dot_v, add(add(uniform(k.v_max), phi), tv)),
                                   exceeds(dot_l, add(add(uniform(k.l_max), phi), tl)));
    const __m128d spin =
        exceeds(_mm_sub_pd(zero, dot3(hvx, hvy, hvz, hlx, hly, hlz)), add(add(uniform(k.delta), tv), tl));
    // The H-cone (fused_hcone_culls).
    const __m128d eta = _mm_set1_pd(k.eta), chord = _mm_set1_pd(0.41421356237309515);
    const __m128d chx = _mm_add_pd(_mm_mul_pd(eta, hvx), hlx), chy = _mm_add_pd(_mm_mul_pd(eta, hvy), hly),
                  chz = _mm_add_pd(_mm_mul_pd(eta, hvz), hlz);
    const __m128d r_h = _mm_mul_pd(
        _mm_add_pd(_mm_mul_pd(_mm_mul_pd(eta, sin_v), _mm_add_pd(one, _mm_mul_pd(chord, _mm_sub_pd(one, cos_v)))),
                   _mm_mul_pd(sin_l, _mm_add_pd(one, _mm_mul_pd(chord, _mm_sub_pd(one, cos_l))))),
        _mm_set1_pd(1 + 4e-16));
    const __m128d len2 = dot3(chx, chy, chz, chx, chy, chz), r_h2 = _mm_mul_pd(r_h, r_h);
    const __m128d len_cos_h = _mm_sqrt_pd(_mm_max_pd(_mm_sub_pd(len2, r_h2), zero));
    const __m128d past_pi = _mm_and_pd(_mm_cmplt_pd(cphi, zero), _mm_cmpgt_pd(_mm_mul_pd(_mm_mul_pd(cphi, cphi), len2),
                                                                              _mm_mul_pd(len_cos_h, len_cos_h)));
    const __m128d limit = _mm_sub_pd(_mm_mul_pd(len_cos_h, cphi), _mm_mul_pd(r_h, sphi));
    const __m128d hdot = _mm_mul_pd(_mm_set1_pd(-k.sigma), dot3(chx, chy, chz, ax, ay, az));
    const __m128d hc = _mm_andnot_pd(
        past_pi, _mm_and_pd(_mm_cmpgt_pd(len2, r_h2),
                            _mm_cmplt_pd(hdot, _mm_sub_pd(limit, _mm_set1_pd(tol::angle * (k.eta + 1))))));
    fused2_verdicts(k, a, b, contains, capsule, slab, side, crit, spin, hc, out);
#else
    out[0] = cull_node_fused(k, a), out[1] = cull_node_fused(k, b);
#endif
}

/// cull_node_fused on four nodes in one AVX2 pass where the CPU has AVX2 (fused_cull_avx2.cpp, chosen at run time),
/// else two cull_node_fused2; each verdict is the scalar one bit for bit.
void cull_node_fused4(const FusedCull& k, const PnNode* const n[4], Culled out[4]);
bool fused_cull_has_avx2();

/// The exact sphere-versus-spindle test (cull_spindle_exact) with sqrt for std::hypot (no overflow is possible at
/// scene sizes; the two differ by an ulp, far inside the ε_ang·ℓ slack).
inline bool fused_spindle_exact_culls(const CullFrame& f, const glm::dvec3& center, double radius) {
    const glm::dvec3 q = center - f.mid;
    const double z = glm::dot(q, f.axis);
    const glm::dvec3 radial = q - z * f.axis;
    const double rho = std::sqrt(glm::dot(radial, radial));
    const double R = f.spindle_r, c = f.spindle_c;
    const double qd = std::sqrt(z * z + (rho + c) * (rho + c));
    double dist;
    if (qd <= R) dist = 0.0;
    else if (R * (rho + c) >= c * qd) dist = qd - R;  // the radial projection lands on the arc
    else dist = std::min(glm::length(center - f.v), glm::length(center - f.l));  // nearest point is a tip
    return dist > radius + tol::angle * std::max(f.ell, 1e-300);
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
    if (k.spindle && fused_spindle_exact_culls(*k.frame, t.center, t.radius)) return Culled::spindle;
    return Culled::none;
}

/// cull_triangle_fused on four triangles (AVX2 where the CPU has it, fused_cull_avx2.cpp): each verdict is the scalar
/// one bit for bit.
void cull_triangle_fused4(const FusedCull& k, const SolverTriangle* const t[4], Culled out[4]);

}  // namespace snell::solver
