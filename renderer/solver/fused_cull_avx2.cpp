// cull_node_fused4 (fused_cull.h): cull_node_fused2's two-lane test on four nodes in AVX2 registers, compiled for
// AVX2 function by function (the rest of snell targets baseline x86-64) and chosen at run time. The operations are
// cull_node_fused2's in the same order, so each lane's verdict is the scalar one bit for bit (no FMA: AVX2 alone
// does not enable it, and a fused multiply-add would round differently).
#include "solver/fused_cull.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

#define SNELL_AVX2 __attribute__((target("avx2")))

namespace snell::solver {

namespace {

struct Lanes {
    __m256d c, s, full;  ///< an angle per lane as CosSin, `full` an all-ones mask
};

SNELL_AVX2 inline __m256d dot3(__m256d ax, __m256d ay, __m256d az, __m256d bx, __m256d by, __m256d bz) {
    return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ax, bx), _mm256_mul_pd(ay, by)), _mm256_mul_pd(az, bz));
}

SNELL_AVX2 inline __m256d gt(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_GT_OS); }
SNELL_AVX2 inline __m256d lt(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_LT_OS); }
SNELL_AVX2 inline __m256d le(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_LE_OS); }
SNELL_AVX2 inline __m256d ge(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_GE_OS); }

/// CosSin's operator+ per lane.
SNELL_AVX2 inline Lanes add(const Lanes& p, const Lanes& q) {
    const __m256d zero = _mm256_setzero_pd();
    Lanes o;
    o.full = _mm256_or_pd(_mm256_or_pd(p.full, q.full), lt(q.c, _mm256_sub_pd(zero, p.c)));
    o.c = _mm256_sub_pd(_mm256_mul_pd(p.c, q.c), _mm256_mul_pd(p.s, q.s));
    o.s = _mm256_max_pd(_mm256_add_pd(_mm256_mul_pd(p.s, q.c), _mm256_mul_pd(p.c, q.s)), zero);
    return o;
}

/// angle_exceeds per lane.
SNELL_AVX2 inline __m256d exceeds(__m256d d, const Lanes& lim) {
    return _mm256_andnot_pd(lim.full, lt(d, _mm256_sub_pd(lim.c, _mm256_set1_pd(tol::angle))));
}

SNELL_AVX2 inline Lanes uniform(const CosSin& x) {
    const __m256d zero = _mm256_setzero_pd();
    return {_mm256_set1_pd(x.c), _mm256_set1_pd(x.s), x.full ? _mm256_cmp_pd(zero, zero, _CMP_EQ_OQ) : zero};
}

}  // namespace

SNELL_AVX2 void cull_node_fused4_avx2(const FusedCull& k, const PnNode* const n[4], Culled out[4]) {
#define SNELL_LANES(expr) _mm256_set_pd(n[3]->expr, n[2]->expr, n[1]->expr, n[0]->expr)
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), eps = _mm256_set1_pd(tol::angle);
    const __m256d cx = SNELL_LANES(center.x), cy = SNELL_LANES(center.y), cz = SNELL_LANES(center.z);
    const __m256d r = SNELL_LANES(radius);
    const __m256d ax = SNELL_LANES(cone.axis.x), ay = SNELL_LANES(cone.axis.y), az = SNELL_LANES(cone.axis.z);
    const __m256d cphi = SNELL_LANES(cone.cos_angle), sphi = SNELL_LANES(cone.sin_angle);
    const __m256d vx = _mm256_set1_pd(k.v.x), vy = _mm256_set1_pd(k.v.y), vz = _mm256_set1_pd(k.v.z);
    const __m256d lx = _mm256_set1_pd(k.l.x), ly = _mm256_set1_pd(k.l.y), lz = _mm256_set1_pd(k.l.z);
    const __m256d sx = _mm256_set1_pd(k.seg.x), sy = _mm256_set1_pd(k.seg.y), sz = _mm256_set1_pd(k.seg.z);
    // The spindle's capsule.
    const __m256d dx = _mm256_sub_pd(cx, vx), dy = _mm256_sub_pd(cy, vy), dz = _mm256_sub_pd(cz, vz);
    const __m256d t = _mm256_min_pd(
        _mm256_max_pd(_mm256_mul_pd(dot3(dx, dy, dz, sx, sy, sz), _mm256_set1_pd(k.inv_seg2)), zero), one);
    const __m256d ox = _mm256_sub_pd(dx, _mm256_mul_pd(t, sx)), oy = _mm256_sub_pd(dy, _mm256_mul_pd(t, sy)),
                  oz = _mm256_sub_pd(dz, _mm256_mul_pd(t, sz));
    const __m256d reach = _mm256_add_pd(r, _mm256_set1_pd(k.capsule));
    const __m256d capsule = gt(dot3(ox, oy, oz, ox, oy, oz), _mm256_mul_pd(reach, reach));
    // The view.
    const __m256d dvx = _mm256_sub_pd(vx, cx), dvy = _mm256_sub_pd(vy, cy), dvz = _mm256_sub_pd(vz, cz);
    const __m256d dlx = _mm256_sub_pd(lx, cx), dly = _mm256_sub_pd(ly, cy), dlz = _mm256_sub_pd(lz, cz);
    const __m256d lv2 = dot3(dvx, dvy, dvz, dvx, dvy, dvz), ll2 = dot3(dlx, dly, dlz, dlx, dly, dlz);
    const __m256d r2 = _mm256_mul_pd(r, r);
    const __m256d dist_v = _mm256_sqrt_pd(lv2), dist_l = _mm256_sqrt_pd(ll2);
    const __m256d contains = _mm256_or_pd(le(lv2, r2), le(ll2, r2));
    const __m256d inv_v = _mm256_div_pd(one, dist_v), inv_l = _mm256_div_pd(one, dist_l);
    const __m256d hvx = _mm256_mul_pd(dvx, inv_v), hvy = _mm256_mul_pd(dvy, inv_v), hvz = _mm256_mul_pd(dvz, inv_v);
    const __m256d hlx = _mm256_mul_pd(dlx, inv_l), hly = _mm256_mul_pd(dly, inv_l), hlz = _mm256_mul_pd(dlz, inv_l);
    const __m256d sin_v = _mm256_mul_pd(r, inv_v), sin_l = _mm256_mul_pd(r, inv_l);
    const __m256d cos_v = _mm256_sqrt_pd(_mm256_max_pd(_mm256_sub_pd(one, _mm256_mul_pd(sin_v, sin_v)), zero));
    const __m256d cos_l = _mm256_sqrt_pd(_mm256_max_pd(_mm256_sub_pd(one, _mm256_mul_pd(sin_l, sin_l)), zero));
    // The slab.
    const __m256d px = SNELL_LANES(plane_axis.x), py = SNELL_LANES(plane_axis.y), pz = SNELL_LANES(plane_axis.z);
    const __m256d plo = SNELL_LANES(plane_lo), phi_ = SNELL_LANES(plane_hi), spread = SNELL_LANES(plane_spread);
    const __m256d al = dot3(px, py, pz, lx, ly, lz), av = dot3(px, py, pz, vx, vy, vz);
    const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
    const __m256d spread_eps = _mm256_add_pd(spread, eps), tiny = _mm256_set1_pd(1e-15);
    const __m256d slack_l =
        _mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(dist_l, r), spread_eps),
                      _mm256_mul_pd(tiny, _mm256_add_pd(_mm256_and_pd(al, abs_mask), _mm256_and_pd(plo, abs_mask))));
    const __m256d slack_v =
        _mm256_add_pd(_mm256_mul_pd(_mm256_add_pd(dist_v, r), spread_eps),
                      _mm256_mul_pd(tiny, _mm256_add_pd(_mm256_and_pd(av, abs_mask), _mm256_and_pd(phi_, abs_mask))));
    const __m256d slab =
        _mm256_and_pd(ge(spread, zero), _mm256_or_pd(lt(_mm256_add_pd(_mm256_sub_pd(al, plo), slack_l), zero),
                                                     gt(_mm256_sub_pd(_mm256_sub_pd(av, phi_), slack_v), zero)));
    // Sidedness, critical angle and the spindle's cone.
    const Lanes tv{cos_v, sin_v, zero}, tl{cos_l, sin_l, zero}, phi{cphi, sphi, zero};
    const __m256d dot_l = dot3(hlx, hly, hlz, ax, ay, az);
    const __m256d dot_v = _mm256_sub_pd(zero, dot3(hvx, hvy, hvz, ax, ay, az));
    const Lanes base{_mm256_sub_pd(zero, sphi), cphi, lt(cphi, zero)};
    const __m256d side = _mm256_or_pd(exceeds(dot_l, add(base, tl)), exceeds(dot_v, add(base, tv)));
    const __m256d crit = _mm256_or_pd(exceeds(dot_v, add(add(uniform(k.v_max), phi), tv)),
                                      exceeds(dot_l, add(add(uniform(k.l_max), phi), tl)));
    const __m256d spin =
        exceeds(_mm256_sub_pd(zero, dot3(hvx, hvy, hvz, hlx, hly, hlz)), add(add(uniform(k.delta), tv), tl));
    // The H-cone.
    const __m256d eta = _mm256_set1_pd(k.eta), chord = _mm256_set1_pd(0.41421356237309515);
    const __m256d chx = _mm256_add_pd(_mm256_mul_pd(eta, hvx), hlx), chy = _mm256_add_pd(_mm256_mul_pd(eta, hvy), hly),
                  chz = _mm256_add_pd(_mm256_mul_pd(eta, hvz), hlz);
    const __m256d r_h = _mm256_mul_pd(
        _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(eta, sin_v),
                                    _mm256_add_pd(one, _mm256_mul_pd(chord, _mm256_sub_pd(one, cos_v)))),
                      _mm256_mul_pd(sin_l, _mm256_add_pd(one, _mm256_mul_pd(chord, _mm256_sub_pd(one, cos_l))))),
        _mm256_set1_pd(1 + 4e-16));
    const __m256d len2 = dot3(chx, chy, chz, chx, chy, chz), r_h2 = _mm256_mul_pd(r_h, r_h);
    const __m256d len_cos_h = _mm256_sqrt_pd(_mm256_max_pd(_mm256_sub_pd(len2, r_h2), zero));
    const __m256d past_pi = _mm256_and_pd(
        lt(cphi, zero), gt(_mm256_mul_pd(_mm256_mul_pd(cphi, cphi), len2), _mm256_mul_pd(len_cos_h, len_cos_h)));
    const __m256d limit = _mm256_sub_pd(_mm256_mul_pd(len_cos_h, cphi), _mm256_mul_pd(r_h, sphi));
    const __m256d hdot = _mm256_mul_pd(_mm256_set1_pd(-k.sigma), dot3(chx, chy, chz, ax, ay, az));
    const __m256d hc = _mm256_andnot_pd(
        past_pi,
        _mm256_and_pd(gt(len2, r_h2), lt(hdot, _mm256_sub_pd(limit, _mm256_set1_pd(tol::angle * (k.eta + 1))))));
    // Combined in cull_node_fused's order.
    const __m256d any_normal = ge(SNELL_LANES(cone.angle), _mm256_set1_pd(k_pi));
#undef SNELL_LANES
    const __m256d all = _mm256_cmp_pd(zero, zero, _CMP_EQ_OQ);
    const __m256d cones = _mm256_andnot_pd(contains, all);
    const __m256d with_normal = _mm256_andnot_pd(any_normal, cones);
    const int m_capsule = k.spindle ? _mm256_movemask_pd(capsule) : 0;
    const int m_slab = k.sidedness ? _mm256_movemask_pd(slab) : 0;
    const int m_side = k.sidedness ? _mm256_movemask_pd(_mm256_and_pd(side, with_normal)) : 0;
    const int m_crit = k.critical ? _mm256_movemask_pd(_mm256_and_pd(crit, with_normal)) : 0;
    const int m_spin = k.spindle ? _mm256_movemask_pd(_mm256_and_pd(spin, cones)) : 0;
    const int m_hc = k.hcone ? _mm256_movemask_pd(_mm256_and_pd(hc, with_normal)) : 0;
    for (int i = 0; i < 4; ++i) {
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

/// cull_triangle_fused's plane sidedness, critical-angle cone and H-cone on four triangles (the exact spindle, with
/// its three cases, stays scalar in the caller); the scalar operations in the same order.
SNELL_AVX2 void cull_triangle_fused4_avx2(const FusedCull& k, const SolverTriangle* const t[4], Culled out[4]) {
#define SNELL_LANES(expr) _mm256_set_pd(t[3]->expr, t[2]->expr, t[1]->expr, t[0]->expr)
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    const __m256d vx = _mm256_set1_pd(k.v.x), vy = _mm256_set1_pd(k.v.y), vz = _mm256_set1_pd(k.v.z);
    const __m256d lx = _mm256_set1_pd(k.l.x), ly = _mm256_set1_pd(k.l.y), lz = _mm256_set1_pd(k.l.z);
    // Plane sidedness: (L − P0)·N_g > 0 and (V − P0)·N_g < 0.
    const __m256d p0x = SNELL_LANES(p0.x), p0y = SNELL_LANES(p0.y), p0z = SNELL_LANES(p0.z);
    const __m256d ngx = SNELL_LANES(ng.x), ngy = SNELL_LANES(ng.y), ngz = SNELL_LANES(ng.z);
    const __m256d sl = dot3(_mm256_sub_pd(lx, p0x), _mm256_sub_pd(ly, p0y), _mm256_sub_pd(lz, p0z), ngx, ngy, ngz);
    const __m256d sv = dot3(_mm256_sub_pd(vx, p0x), _mm256_sub_pd(vy, p0y), _mm256_sub_pd(vz, p0z), ngx, ngy, ngz);
    const __m256d plane =
        _mm256_andnot_pd(_mm256_and_pd(gt(sl, zero), lt(sv, zero)), _mm256_cmp_pd(zero, zero, _CMP_EQ_OQ));
    // The view.
    const __m256d cx = SNELL_LANES(center.x), cy = SNELL_LANES(center.y), cz = SNELL_LANES(center.z),
                  r = SNELL_LANES(radius);
    const __m256d dvx = _mm256_sub_pd(vx, cx), dvy = _mm256_sub_pd(vy, cy), dvz = _mm256_sub_pd(vz, cz);
    const __m256d dlx = _mm256_sub_pd(lx, cx), dly = _mm256_sub_pd(ly, cy), dlz = _mm256_sub_pd(lz, cz);
    const __m256d lv2 = dot3(dvx, dvy, dvz, dvx, dvy, dvz), ll2 = dot3(dlx, dly, dlz, dlx, dly, dlz);
    const __m256d r2 = _mm256_mul_pd(r, r);
    const __m256d contains = _mm256_or_pd(le(lv2, r2), le(ll2, r2));
    const __m256d inv_v = _mm256_div_pd(one, _mm256_sqrt_pd(lv2)), inv_l = _mm256_div_pd(one, _mm256_sqrt_pd(ll2));
    const __m256d hvx = _mm256_mul_pd(dvx, inv_v), hvy = _mm256_mul_pd(dvy, inv_v), hvz = _mm256_mul_pd(dvz, inv_v);
    const __m256d hlx = _mm256_mul_pd(dlx, inv_l), hly = _mm256_mul_pd(dly, inv_l), hlz = _mm256_mul_pd(dlz, inv_l);
    const __m256d sin_v = _mm256_mul_pd(r, inv_v), sin_l = _mm256_mul_pd(r, inv_l);
    const __m256d cos_v = _mm256_sqrt_pd(_mm256_max_pd(_mm256_sub_pd(one, _mm256_mul_pd(sin_v, sin_v)), zero));
    const __m256d cos_l = _mm256_sqrt_pd(_mm256_max_pd(_mm256_sub_pd(one, _mm256_mul_pd(sin_l, sin_l)), zero));
    // The critical-angle cone.
    const __m256d ax = SNELL_LANES(cone.axis.x), ay = SNELL_LANES(cone.axis.y), az = SNELL_LANES(cone.axis.z);
    const __m256d cphi = SNELL_LANES(cone.cos_angle), sphi = SNELL_LANES(cone.sin_angle);
    const Lanes tv{cos_v, sin_v, zero}, tl{cos_l, sin_l, zero}, phi{cphi, sphi, zero};
    const __m256d dot_v = _mm256_sub_pd(zero, dot3(hvx, hvy, hvz, ax, ay, az));
    const __m256d dot_l = dot3(hlx, hly, hlz, ax, ay, az);
    const __m256d crit = _mm256_or_pd(exceeds(dot_v, add(add(uniform(k.v_max), phi), tv)),
                                      exceeds(dot_l, add(add(uniform(k.l_max), phi), tl)));
    // The H-cone.
    const __m256d eta = _mm256_set1_pd(k.eta), chord = _mm256_set1_pd(0.41421356237309515);
    const __m256d chx = _mm256_add_pd(_mm256_mul_pd(eta, hvx), hlx), chy = _mm256_add_pd(_mm256_mul_pd(eta, hvy), hly),
                  chz = _mm256_add_pd(_mm256_mul_pd(eta, hvz), hlz);
    const __m256d r_h = _mm256_mul_pd(
        _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(eta, sin_v),
                                    _mm256_add_pd(one, _mm256_mul_pd(chord, _mm256_sub_pd(one, cos_v)))),
                      _mm256_mul_pd(sin_l, _mm256_add_pd(one, _mm256_mul_pd(chord, _mm256_sub_pd(one, cos_l))))),
        _mm256_set1_pd(1 + 4e-16));
    const __m256d len2 = dot3(chx, chy, chz, chx, chy, chz), r_h2 = _mm256_mul_pd(r_h, r_h);
    const __m256d len_cos_h = _mm256_sqrt_pd(_mm256_max_pd(_mm256_sub_pd(len2, r_h2), zero));
    const __m256d past_pi = _mm256_and_pd(
        lt(cphi, zero), gt(_mm256_mul_pd(_mm256_mul_pd(cphi, cphi), len2), _mm256_mul_pd(len_cos_h, len_cos_h)));
    const __m256d limit = _mm256_sub_pd(_mm256_mul_pd(len_cos_h, cphi), _mm256_mul_pd(r_h, sphi));
    const __m256d hdot = _mm256_mul_pd(_mm256_set1_pd(-k.sigma), dot3(chx, chy, chz, ax, ay, az));
    const __m256d hc = _mm256_andnot_pd(
        past_pi,
        _mm256_and_pd(gt(len2, r_h2), lt(hdot, _mm256_sub_pd(limit, _mm256_set1_pd(tol::angle * (k.eta + 1))))));
    const __m256d any_normal = ge(SNELL_LANES(cone.angle), _mm256_set1_pd(k_pi));
#undef SNELL_LANES
    const __m256d cones = _mm256_andnot_pd(_mm256_or_pd(contains, any_normal), _mm256_cmp_pd(zero, zero, _CMP_EQ_OQ));
    const int m_plane = k.sidedness ? _mm256_movemask_pd(plane) : 0;
    const int m_crit = k.critical ? _mm256_movemask_pd(_mm256_and_pd(crit, cones)) : 0;
    const int m_hc = k.hcone ? _mm256_movemask_pd(_mm256_and_pd(hc, cones)) : 0;
    for (int i = 0; i < 4; ++i) {
        const int bit = 1 << i;
        out[i] = (m_plane & bit)  ? Culled::plane
                 : (m_crit & bit) ? Culled::critical
                 : (m_hc & bit)   ? Culled::hcone
                                  : Culled::none;
        if (out[i] == Culled::none && k.spindle && fused_spindle_exact_culls(*k.frame, t[i]->center, t[i]->radius))
            out[i] = Culled::spindle;
    }
}

bool fused_cull_has_avx2() {
    static const bool has = __builtin_cpu_supports("avx2");
    return has;
}

void cull_triangle_fused4(const FusedCull& k, const SolverTriangle* const t[4], Culled out[4]) {
    if (fused_cull_has_avx2()) return cull_triangle_fused4_avx2(k, t, out);
    for (int i = 0; i < 4; ++i) out[i] = cull_triangle_fused(k, *t[i]);
}

void cull_node_fused4(const FusedCull& k, const PnNode* const n[4], Culled out[4]) {
    if (fused_cull_has_avx2()) return cull_node_fused4_avx2(k, n, out);
    cull_node_fused2(k, *n[0], *n[1], out);
    cull_node_fused2(k, *n[2], *n[3], out + 2);
}

}  // namespace snell::solver

#else

namespace snell::solver {

bool fused_cull_has_avx2() { return false; }

void cull_triangle_fused4(const FusedCull& k, const SolverTriangle* const t[4], Culled out[4]) {
    for (int i = 0; i < 4; ++i) out[i] = cull_triangle_fused(k, *t[i]);
}

void cull_node_fused4(const FusedCull& k, const PnNode* const n[4], Culled out[4]) {
    cull_node_fused2(k, *n[0], *n[1], out);
    cull_node_fused2(k, *n[2], *n[3], out + 2);
}

}  // namespace snell::solver

#endif
