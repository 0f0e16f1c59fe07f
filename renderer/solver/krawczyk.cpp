// Krawczyk's existence/uniqueness test (Krawczyk 1969; Moore 1977) for the half-vector system on a sub-triangle.
#include "solver/krawczyk.h"

#include "core/math.h"
#include "solver/root_exclusion.h"

#include <algorithm>
#include <cmath>

namespace snell::solver {

namespace {

IVec3 ivec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

/// Enclosures over the box: g(X) and the 2×2 Jacobian G(X). `ok` is false when a length may vanish.
struct Enclosure {
    Interval g[2];
    Interval jac[2][2];  ///< jac[i][s] = ∂g_i/∂s
    bool ok = false;
};

struct Frame {
    glm::dvec3 t1, t2;  ///< B = [t1 t2], orthonormal in the triangle plane
};

Frame make_frame(const SolverTriangle& t) {
    Frame f;
    f.t1 = glm::normalize(t.p1 - t.p0);
    f.t2 = glm::cross(t.ng, f.t1);
    return f;
}

Enclosure enclose(const SolverTriangle& t, const TriangleQuery& q, const Frame& fr, Interval u, Interval v,
                  bool with_jacobian) {
    Enclosure e;
    const glm::dvec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    IVec3 p = ivec(t.p0) + u * ivec(e1) + v * ivec(e2);
    // A light at infinity: w_L is the fixed ω_L (a point interval) and does not move with P.
    IVec3 to_v = ivec(q.v) - p, to_l = q.l_at_infinity ? ivec(q.l) : ivec(q.l) - p;
    Interval d_v = length(to_v), d_l = q.l_at_infinity ? Interval(1.0) : length(to_l);
    if (!(d_v.lo > 0) || !(d_l.lo > 0)) return e;
    IVec3 w_v = to_v / d_v, w_l = q.l_at_infinity ? ivec(q.l) : to_l / d_l;
    IVec3 ht = Interval(q.eta) * w_v + w_l;
    Interval h_len = length(ht);
    Interval w = Interval(1.0) - u - v;
    IVec3 nt = w * ivec(t.n0) + u * ivec(t.n1) + v * ivec(t.n2);
    Interval n_len = length(nt);
    if (!(h_len.lo > 0) || !(n_len.lo > 0)) return e;
    IVec3 h = ht / h_len, ns = nt / n_len;
    IVec3 f = h + Interval(q.sigma) * ns;
    e.g[0] = dot(ivec(fr.t1), f);
    e.g[1] = dot(ivec(fr.t2), f);
    if (with_jacobian) {
        const glm::dvec3 es[2] = {e1, e2};
        const glm::dvec3 dn[2] = {t.n1 - t.n0, t.n2 - t.n0};
        for (int s = 0; s < 2; ++s) {
            IVec3 ie = ivec(es[s]);
            IVec3 dwv = Interval(-1.0) * ((ie - dot(w_v, ie) * w_v) / d_v);
            IVec3 dwl = q.l_at_infinity ? ivec(glm::dvec3(0.0)) : Interval(-1.0) * ((ie - dot(w_l, ie) * w_l) / d_l);
            IVec3 dht = Interval(q.eta) * dwv + dwl;
            IVec3 dh = (dht - dot(h, dht) * h) / h_len;
            IVec3 in = ivec(dn[s]);
            IVec3 dns = (in - dot(ns, in) * ns) / n_len;
            IVec3 df = dh + Interval(q.sigma) * dns;
            e.jac[0][s] = dot(ivec(fr.t1), df);
            e.jac[1][s] = dot(ivec(fr.t2), df);
        }
    }
    e.ok = e.g[0].valid() && e.g[1].valid();
    return e;
}

/// Point Jacobian of g and its inverse; false when nearly singular.
bool point_inverse(const SolverTriangle& t, const TriangleQuery& q, const Frame& fr, glm::dvec2 y, double inv[2][2],
                   glm::dvec2* g_out) {
    Residual r = evaluate_residual(t, q, y);
    if (!r.valid) return false;
    glm::dvec3 ju, jv;
    residual_jacobian(t, q, r, ju, jv);
    double a = glm::dot(fr.t1, ju), b = glm::dot(fr.t1, jv), c = glm::dot(fr.t2, ju), d = glm::dot(fr.t2, jv);
    double det = a * d - b * c;
    double scale = std::abs(a) + std::abs(b) + std::abs(c) + std::abs(d);
    if (!(std::abs(det) > 1e-12 * scale * scale)) return false;
    inv[0][0] = d / det, inv[0][1] = -b / det, inv[1][0] = -c / det, inv[1][1] = a / det;
    if (g_out) *g_out = {glm::dot(fr.t1, r.f), glm::dot(fr.t2, r.f)};
    return true;
}

struct KResult {
    KrawczykVerdict verdict = KrawczykVerdict::undecided;
    bool have_k = false;  ///< K(X) was computed
    Interval ku, kv;      ///< K(X)
    double y_inv[2][2]{};
    glm::dvec2 y{0.0};
};

KResult krawczyk(const SolverTriangle& t, const TriangleQuery& q, const Frame& fr, Interval u, Interval v) {
    KResult out;
    Enclosure box = enclose(t, q, fr, u, v, true);
    if (!box.ok) return out;
    if (!box.g[0].contains(0.0) || !box.g[1].contains(0.0)) {  // exclusion pre-test
        out.verdict = KrawczykVerdict::no_root;
        return out;
    }
    glm::dvec2 y(u.mid(), v.mid());
    out.y = y;
    if (!point_inverse(t, q, fr, y, out.y_inv, nullptr)) return out;
    Enclosure at_y = enclose(t, q, fr, Interval(y.x), Interval(y.y), false);  // rigorous g(y)
    if (!at_y.ok) return out;
    const double(&Y)[2][2] = out.y_inv;
    Interval dx[2] = {u - y.x, v - y.y};
    Interval k[2];
    for (int i = 0; i < 2; ++i) {
        Interval yg = Interval(Y[i][0]) * at_y.g[0] + Interval(Y[i][1]) * at_y.g[1];
        Interval sum = Interval(y[i]) - yg;
        for (int j = 0; j < 2; ++j) {
            // (I − Y·G(X))_ij
            Interval m =
                Interval(i == j ? 1.0 : 0.0) - (Interval(Y[i][0]) * box.jac[0][j] + Interval(Y[i][1]) * box.jac[1][j]);
            sum = sum + m * dx[j];
        }
        k[i] = sum;
    }
    out.ku = k[0], out.kv = k[1];
    out.have_k = true;
    Interval cu = intersect(k[0], u), cv = intersect(k[1], v);
    if (cu.lo > cu.hi || cv.lo > cv.hi) out.verdict = KrawczykVerdict::no_root;
    else if (k[0].lo > u.lo && k[0].hi < u.hi && k[1].lo > v.lo && k[1].hi < v.hi)
        out.verdict = KrawczykVerdict::unique_root;
    return out;
}

Interval span(double a, double b, double c) { return {std::min({a, b, c}), std::max({a, b, c})}; }

}  // namespace

KrawczykVerdict krawczyk_test(const SolverTriangle& t, const TriangleQuery& q, Interval u, Interval v) {
    return krawczyk(t, q, make_frame(t), u, v).verdict;
}

void solve_triangle_krawczyk(const SolverTriangle& t, const TriangleQuery& q, int max_depth, std::vector<Root>& roots,
                             SolverStats& stats, const TriangleShape* shape_in) {
    const Frame fr = make_frame(t);
    const TriangleShape shape = shape_in ? *shape_in : triangle_shape(t);
    const glm::dvec2 seed = straight_line_seed(t, q);
    std::vector<SubTriangle> stack;
    stack.push_back(SubTriangle{});
    while (!stack.empty()) {
        SubTriangle s = stack.back();
        stack.pop_back();
        // The Taylor-model exclusion (root_exclusion.h) before the interval test: about one Gauss–Newton iteration
        // against Krawczyk's interval Jacobian, and it proves far more boxes empty than the natural interval extension
        // g(X) does (Krawczyk tests per receiver on the bumpy sphere 308 → 9, on the Pool 126 → 9; the whole triangle
        // is tested in solve_triangle). A box it excludes holds no root. Only a depth-cap run seeded in it could have
        // reached a root elsewhere; the cap below no longer depends on such luck.
        if (s.depth > 0 && excludes_roots(t, q, s, shape)) {
            ++stats.subtriangles_excluded;
            continue;
        }
        Interval u = span(s.a.x, s.b.x, s.c.x), v = span(s.a.y, s.b.y, s.c.y);
        ++stats.krawczyk_tests;
        KResult k = krawczyk(t, q, fr, u, v);
        if (k.verdict == KrawczykVerdict::undecided && k.have_k && k.ku.valid() && k.kv.valid()) {
            // One retry on the contracted box X ∩ K(X) (§5.1 step 5).
            Interval cu = intersect(k.ku, u), cv = intersect(k.kv, v);
            if (cu.lo <= cu.hi && cv.lo <= cv.hi && (cu.width() < u.width() || cv.width() < v.width())) {
                ++stats.krawczyk_tests;
                KResult k2 = krawczyk(t, q, fr, cu, cv);
                if (k2.verdict != KrawczykVerdict::undecided) k = k2, u = cu, v = cv;
            }
        }
        if (k.verdict == KrawczykVerdict::no_root) continue;
        if (k.verdict == KrawczykVerdict::unique_root) {
            // Damped GN from the seed; if it fails or leaves the box, the simplified Newton x ← x − Y g(x)
            // from the box centre, a contraction on a certified box.
            glm::dvec2 uv(std::clamp(seed.x, u.lo, u.hi), std::clamp(seed.y, v.lo, v.hi));
            bool ok =
                gauss_newton(t, q, uv, std::max(u.width(), v.width()), stats) && u.contains(uv.x) && v.contains(uv.y);
            if (!ok) {
                uv = k.y;
                for (int it = 0; it < 60; ++it) {
                    Residual r = evaluate_residual(t, q, uv);
                    if (!r.valid) break;
                    glm::dvec2 g(glm::dot(fr.t1, r.f), glm::dot(fr.t2, r.f));
                    uv -= glm::dvec2(k.y_inv[0][0] * g.x + k.y_inv[0][1] * g.y,
                                     k.y_inv[1][0] * g.x + k.y_inv[1][1] * g.y);
                    if (glm::length(r.f) < tol::gauss_newton) break;
                }
                ok = true;
            }
            if (ok && accept_root(t, q, uv, stats))
                roots.push_back({t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0), uv, true});
            continue;
        }
        if (s.depth < max_depth) {
            ++stats.subdivisions;
            SubTriangle children[4];
            split4(s, children);
            for (const SubTriangle& c : children) stack.push_back(c);
            continue;
        }
        // Depth cap: plain damped Gauss–Newton, every accepted root flagged uncertified. A box still undecided here is
        // typically a fold holding two close roots (ExhaustiveTruth's constructed pairs: 0.001 apart, both in one box
        // of side 1/256). From the clamped straight-line seed alone the second was found only when some neighbouring
        // cap box's run happened to reach it, and with empty boxes skipped no such run is left. So the box runs from
        // six seeds, the straight-line seed, its centroid and its quarters' centroids (the caller dedupes).
        SubTriangle quarter[4];
        split4(s, quarter);
        const glm::dvec2 seeds[6] = {clamp_into(s, seed),
                                     (s.a + s.b + s.c) / 3.0,
                                     (quarter[0].a + quarter[0].b + quarter[0].c) / 3.0,
                                     (quarter[1].a + quarter[1].b + quarter[1].c) / 3.0,
                                     (quarter[2].a + quarter[2].b + quarter[2].c) / 3.0,
                                     (quarter[3].a + quarter[3].b + quarter[3].c) / 3.0};
        bool found = false;
        for (const glm::dvec2& start : seeds) {
            glm::dvec2 uv = start;
            if (!gauss_newton(t, q, uv, std::ldexp(1.0, -s.depth), stats) || !accept_root(t, q, uv, stats)) continue;
            roots.push_back({t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0), uv, false});
            found = true;
        }
        stats.uncertified_roots += found;  // one per cap box that returned roots, as before
    }
}

}  // namespace snell::solver
