// Following one root along the receiver line and integrating over its piece (root_curve.h).
#include "solver/root_curve.h"

#include "solver/connect.h"
#include "solver/triangle_solve.h"

#include <algorithm>
#include <cmath>

namespace snell::solver {

TriangleQuery make_receiver_query(const BoundaryMesh& mesh, const SolverTriangle& t, const glm::dvec3& v,
                                  const glm::dvec3& l, bool l_at_infinity) {
    TriangleQuery q;
    q.l = l, q.eta = mesh.eta;
    q.l_at_infinity = l_at_infinity;
    q.sigma = mesh.eta > 1 ? 1.0 : -1.0;
    q.eps_len = tol::length_rel * mesh.scale;
    q.v = effective_receiver(t, v, q.eps_len);  // as solve_triangle sees it (§10)
    return q;
}

namespace {

/// The root of one triangle near a predicted (u, v), for one receiver.
struct Probe {
    bool converged = false;  ///< a root of the (extended) triangle's system was found near the prediction
    bool inside = false;     ///< and it lies in the triangle (half-open ownership)
    glm::dvec2 uv{0.0};
    glm::dvec3 p{0.0};
    int sign = 0;  ///< sign of det(BᵀJ) (shading normals), 0 for flat and index-matched triangles
};

int det_sign(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv) {
    double det = 0;
    if (!projected_jacobian_det(t, q, uv, det)) return 0;
    return det > 0 ? 1 : det < 0 ? -1 : 0;
}

Probe probe(const BoundaryMesh& mesh, const SolverTriangle& t, const glm::dvec3& v, const glm::dvec3& l,
            bool l_at_infinity, const glm::dvec2& predicted, SolverStats& stats, const glm::dvec3* near = nullptr) {
    Probe pr;
    const TriangleQuery q = make_receiver_query(mesh, t, v, l, l_at_infinity);
    if (std::abs(mesh.eta - 1.0) < tol::index_matched) {
        if (!segment_hits_plane(t, v, l, pr.p, l_at_infinity)) return pr;
        pr.uv = barycentrics(t, pr.p);
    } else if (t.flat) {
        uint32_t iterations = 0;
        bool ok = solve_flat_plane(t, q, pr.p, iterations, near);
        stats.newton_1d_iterations += iterations;
        if (!ok) return pr;
        pr.uv = barycentrics(t, pr.p);
    } else {
        // Gauss–Newton from the prediction with the step clamp of a quarter triangle: it should find the root
        // the prediction is near, not wander to another one (the caller also checks the distance and the sign).
        pr.uv = predicted;
        if (!gauss_newton(t, q, pr.uv, 0.25, stats) || !accept_root(t, q, pr.uv, stats)) return pr;
        pr.p = t.p0 + pr.uv.x * (t.p1 - t.p0) + pr.uv.y * (t.p2 - t.p0);
        pr.sign = det_sign(t, q, pr.uv);
    }
    pr.converged = true;
    pr.inside = inside_owned(t, pr.uv, band_width(q, pr.p));
    return pr;
}

/// Which barycentric (0: 1 − u − v, 1: u, 2: v) crosses 0 first on the straight step from `in` (inside) to `out`.
int crossed_barycentric(const glm::dvec2& in, const glm::dvec2& out) {
    const double w_in[3] = {1.0 - in.x - in.y, in.x, in.y};
    const double w_out[3] = {1.0 - out.x - out.y, out.x, out.y};
    int edge = 0;
    double s = 2.0;
    for (int i = 0; i < 3; ++i) {
        if (!(w_out[i] < 0)) continue;
        double a = std::max(w_in[i], 0.0), si = a / (a - w_out[i]);
        if (si < s) s = si, edge = i;
    }
    return edge;
}

/// Triangles the point location may walk across in one step (a step may cross several small triangles).
constexpr int k_walk = 32;

/// The triangle of the mesh near a point of the surface: walk from `from` across the edge of the most negative
/// barycentric until the point is inside (shading-normal neighbours only), at most k_walk steps. Returns the
/// triangle reached and the point's barycentrics there.
uint32_t locate(const BoundaryMesh& mesh, uint32_t from, const glm::dvec3& p, glm::dvec2& uv) {
    uint32_t cur = from;
    for (int hop = 0;; ++hop) {
        const SolverTriangle& t = mesh.triangles[cur];
        uv = barycentrics(t, p);
        const double w[3] = {1.0 - uv.x - uv.y, uv.x, uv.y};
        int edge = int(std::min_element(w, w + 3) - w);
        if (!(w[edge] < 0) || hop >= k_walk) return cur;
        uint32_t nb = t.neighbor[edge];
        if (nb == UINT32_MAX || mesh.triangles[nb].flat) return cur;
        cur = nb;
    }
}

}  // namespace

void trace_half_piece(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t0,
                      const Connection& start, int direction, const SolverOptions& o, const TraceOptions& to,
                      HalfPiece& out, SolverStats& stats) {
    uint32_t tri_index = start.triangle;
    const bool shading = follows_shading_normals(mesh, tri_index);
    const double len = std::max(line.t_hi - line.t_lo, 0.0);
    const double bound = direction > 0 ? line.t_hi : line.t_lo;
    out.nodes.clear();
    out.nodes.push_back({t0, start});
    ++stats.pieces_traced;
    const int sign0 = shading ? branch_sign(mesh, start, line.at(t0), l, line.l_at_infinity) : 0;

    double t = t0, t_prev = t0, h = (shading ? to.first_step : to.first_step_flat) * len;
    glm::dvec2 uv = start.uv;
    glm::dvec3 p = start.p, p_prev = start.p;
    double D = start.D;
    bool have_prev = false;
    for (;;) {
        if (direction * (bound - t) <= 0) {
            out.end = PieceEnd::segment, out.t_end = bound;
            break;
        }
        if (int(out.nodes.size()) >= to.max_nodes) {
            out.end = PieceEnd::budget, out.t_end = t;
            break;
        }
        double t_try = t + direction * h;
        if (direction * (t_try - bound) >= 0) t_try = bound;
        const double step = std::abs(t_try - t);
        // Predict P linearly in t (world space), find the triangle holding the prediction, solve there; the first
        // step in the start's own triangle: a start on an edge (a curve seed) is located on either side by rounding,
        // and where the neighbour holds the other branch (the root curve kinks at edges) every halved step failed
        // there, leaving a one-node piece (the bumpy sphere's largest spikes with the curve search).
        const glm::dvec3 p_pred = have_prev ? p + (p - p_prev) * ((t_try - t) / (t - t_prev)) : p;
        uint32_t cand = tri_index;
        glm::dvec2 uv_pred = uv;
        if (shading && have_prev) cand = locate(mesh, tri_index, p_pred, uv_pred);
        Probe pr = probe(mesh, mesh.triangles[cand], line.at(t_try), l, line.l_at_infinity, uv_pred, stats, &p_pred);
        // Gauss–Newton may land just outside the predicted triangle: relocate once from where it landed.
        if (shading && pr.converged && !pr.inside) {
            glm::dvec2 uv2;
            uint32_t c2 = locate(mesh, cand, pr.p, uv2);
            if (c2 != cand) {
                Probe p2 = probe(mesh, mesh.triangles[c2], line.at(t_try), l, line.l_at_infinity, uv2, stats);
                if (p2.converged) pr = p2, cand = c2;
            }
        }
        // The same root: near the prediction (relative to how far it moved on the last step) and on the same side
        // of any fold. A root of another branch or another part of the surface is not this piece.
        const double radius = mesh.triangles[cand].radius;
        const bool same = pr.converged &&
                          (!shading || (pr.sign == sign0 && glm::length(pr.p - p_pred) <=
                                                                std::max(0.2 * radius, 2.0 * glm::length(p - p_prev))));
        if (same && pr.inside) {
            Connection c;
            if (build_connection(mesh, cand, Root{pr.p, pr.uv, true}, line.at(t_try), l, o, c, stats,
                                 line.l_at_infinity)) {
                out.nodes.push_back({t_try, c});
                ++stats.piece_nodes;
                if (cand != tri_index) ++stats.piece_crossings;
                // Step control on the irradiance (1/D) and, for flat triangles, on the distance to the edges.
                double change = std::abs(c.D / D - 1.0) / (shading ? to.target_change : to.target_change_flat);
                if (!shading) change = std::max(change, glm::length(pr.uv - uv) / to.target_move);
                t_prev = t, p_prev = p;
                t = t_try, p = pr.p, uv = pr.uv, D = c.D, tri_index = cand;
                have_prev = true;
                h = std::min((shading ? to.max_step : to.max_step_flat) * len,
                             step * std::clamp(1.0 / std::max(change, 1e-12), 0.5, 2.0));
                continue;
            }
        } else if (same && !shading) {
            // A flat triangle's root left it across an edge between t and t_try. The barycentric that crossed is
            // smooth in t: regula falsi (Illinois) on it finds the crossing to 1e-6 of the segment in a few plane
            // solves, and a last node there closes the trapezoids. (With shading normals the root goes on in the
            // neighbour, found above; where there is none the bracketing below ends it.)
            const int edge = crossed_barycentric(uv, pr.uv);
            auto w_of = [edge](const glm::dvec2& b) { return edge == 0 ? 1.0 - b.x - b.y : edge == 1 ? b.x : b.y; };
            double ta = t, tb = t_try, wa = std::max(w_of(uv), 0.0), wb = w_of(pr.uv);
            glm::dvec3 pe = pr.p;
            glm::dvec2 uve = pr.uv;
            int kept = 0;
            for (int it = 0; it < 8 && std::abs(tb - ta) > 1e-6 * len; ++it) {
                double tm = tb - wb * (tb - ta) / (wb - wa);
                // Inside the bracket, or its middle: where the root left by the ownership band of an edge, not by a
                // barycentric turning negative, wb ≥ 0 and the secant points outside (the Vulkan twin found it).
                if (!(tm > std::min(ta, tb) && tm < std::max(ta, tb))) tm = 0.5 * (ta + tb);
                Probe pm = probe(mesh, mesh.triangles[tri_index], line.at(tm), l, line.l_at_infinity, uv, stats, &p);
                if (!pm.converged) break;
                double wm = w_of(pm.uv);
                pe = pm.p, uve = pm.uv;
                if (wm >= 0) {
                    ta = tm, wa = wm;
                    if (kept == -1) wb *= 0.5;  // Illinois: halve the end that stayed
                    kept = -1;
                } else {
                    tb = tm, wb = wm;
                    if (kept == 1) wa *= 0.5;
                    kept = 1;
                }
            }
            out.end = PieceEnd::edge;
            out.t_end = 0.5 * (ta + tb);
            Connection c;
            if (build_connection(mesh, tri_index, Root{pe, uve, true}, line.at(out.t_end), l, o, c, stats,
                                 line.l_at_infinity)) {
                out.nodes.push_back({out.t_end, c});
                ++stats.piece_nodes;
            }
            break;
        }
        // No root of this piece at t_try: halve towards the last node until the bracket is fine enough.
        h = 0.5 * step;
        if (h < to.vanish_resolution * len) {
            out.end = PieceEnd::vanished;
            out.t_end = t + direction * h;  // the middle of the bracket [t, t + 2h]
            break;
        }
    }
    ++stats.piece_ends[uint32_t(out.end)];
}

namespace {

/// A half piece's fold at an edge (find_fold_partner): normals interpolated per triangle are only continuous across
/// an edge, so the root curve kinks there and t along it often turns at the kink, not at a smooth fold: the piece in
/// one triangle and the other root's piece in the neighbour are born together at the edge, at a distance from it ∝
/// |t − t_f| (not √), which the quadratic in σ does not model. The partner is then the neighbour's root of the other
/// branch: Gauss–Newton in the neighbour across the edge nearest the last node, from the node's position, at the last
/// three nodes and at 10⁻⁵ and 10⁻⁴ of the segment from the fold on the piece's side (a half traced from a seed at the
/// kink itself has one node, where both roots coincide on the edge and the partner is not yet inside the neighbour).
bool find_kink_partner(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, const HalfPiece& h,
                       int sign, const SolverOptions& o, double& t_partner, Connection& partner, SolverStats& stats) {
    const size_t n = h.nodes.size();
    const PieceNode& last = h.nodes.back();
    const SolverTriangle& t = mesh.triangles[last.c.triangle];
    const double w[3] = {1.0 - last.c.uv.x - last.c.uv.y, last.c.uv.x, last.c.uv.y};
    const int edge = int(std::min_element(w, w + 3) - w);
    // Only next to an edge: 5% of the triangle in barycentrics (the last node lies within the vanish resolution of a
    // kink).
    const uint32_t other = t.neighbor[edge];
    if (!(w[edge] < 0.05) || other == UINT32_MAX || !follows_shading_normals(mesh, other)) return false;
    const SolverTriangle& b = mesh.triangles[other];
    const double len = line.t_hi - line.t_lo, away = h.t_end > last.t ? -1.0 : 1.0;  // from the fold into the piece
    double ts[5];
    int count = 0;
    for (size_t k = 0; k < std::min<size_t>(n, 3); ++k) ts[count++] = h.nodes[n - 1 - k].t;
    for (double f : {1e-5, 1e-4}) {
        const double tk = h.t_end + away * f * len;
        if (tk > line.t_lo && tk < line.t_hi) ts[count++] = tk;
    }
    for (int k = 0; k < count; ++k) {
        const glm::dvec3 v = line.at(ts[k]);
        const Probe pr = probe(mesh, b, v, l, line.l_at_infinity, barycentrics(b, last.c.p), stats);
        if (!pr.converged || !pr.inside || pr.sign != -sign || !(glm::length(pr.p - last.c.p) > 0)) continue;
        if (!build_connection(mesh, other, Root{pr.p, pr.uv, true}, v, l, o, partner, stats, line.l_at_infinity))
            continue;
        t_partner = ts[k];
        ++stats.fold_partners;
        return true;
    }
    return false;
}

}  // namespace

bool find_fold_partner(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, const HalfPiece& h,
                       int sign, const SolverOptions& o, double& t_partner, Connection& partner, SolverStats& stats,
                       bool kinks) {
    const size_t n = h.nodes.size();
    if (h.end != PieceEnd::vanished || n == 0 || sign == 0 || !follows_shading_normals(mesh, h.nodes.back().c.triangle))
        return false;
    if (n < 3) return kinks && find_kink_partner(mesh, line, l, h, sign, o, t_partner, partner, stats);
    // σ of node i from the fold; the half's σ-extent is the first node's.
    auto sigma_of = [&](size_t i) { return std::sqrt(std::abs(h.t_end - h.nodes[i].t)); };
    const double extent = sigma_of(0);
    // The node (from the fold end) whose σ first reaches `target`.
    auto node_at = [&](double target) {
        size_t i = n - 1;
        while (i > 0 && sigma_of(i) < target) --i;
        return i;
    };
    // Seeds at σ ≈ ½, ¼, ⅛ of the extent: far enough from the fold that the two roots are distinct and the partner's
    // own piece has room to be traced back to the fold (seeded within ~1e-4 of the fold, the partner's value there was
    // off by orders of magnitude and its piece one node long), near enough for the quadratic in σ to hold.
    for (double fraction : {0.5, 0.25, 0.125}) {
        const size_t ib = node_at(fraction * extent), im = node_at(0.5 * fraction * extent), il = n - 1;
        if (!(ib < im && im < il)) continue;
        const size_t id[3] = {ib, im, il};
        double s[3];
        glm::dvec3 p[3];
        for (int i = 0; i < 3; ++i) s[i] = sigma_of(id[i]), p[i] = h.nodes[id[i]].c.p;
        if (!(s[0] > s[1] && s[1] > s[2])) continue;
        // Lagrange's quadratic through (s_i, P_i), evaluated at the other branch's σ = −s_b.
        glm::dvec3 seed(0.0);
        for (int i = 0; i < 3; ++i) {
            double w = 1.0;
            for (int j = 0; j < 3; ++j)
                if (j != i) w *= (-s[0] - s[j]) / (s[i] - s[j]);
            seed += w * p[i];
        }
        const PieceNode& node = h.nodes[ib];
        glm::dvec2 uv;
        uint32_t tri = locate(mesh, node.c.triangle, seed, uv);
        const glm::dvec3 v = line.at(node.t);
        Probe pr = probe(mesh, mesh.triangles[tri], v, l, line.l_at_infinity, uv, stats);
        if (pr.converged && !pr.inside) {
            glm::dvec2 uv2;
            uint32_t t2 = locate(mesh, tri, pr.p, uv2);
            if (t2 != tri) {
                Probe p2 = probe(mesh, mesh.triangles[t2], v, l, line.l_at_infinity, uv2, stats);
                if (p2.converged) pr = p2, tri = t2;
            }
        }
        // The other branch: the opposite det sign, and not the node's own root.
        if (!pr.converged || !pr.inside || pr.sign != -sign || !(glm::length(pr.p - node.c.p) > 0)) continue;
        if (!build_connection(mesh, tri, Root{pr.p, pr.uv, true}, v, l, o, partner, stats, line.l_at_infinity))
            continue;
        t_partner = node.t;
        ++stats.fold_partners;
        return true;
    }
    return kinks && find_kink_partner(mesh, line, l, h, sign, o, t_partner, partner, stats);
}

bool follows_shading_normals(const BoundaryMesh& mesh, uint32_t triangle) {
    return !mesh.triangles[triangle].flat && std::abs(mesh.eta - 1.0) >= tol::index_matched;
}

int branch_sign(const BoundaryMesh& mesh, const Connection& root, const glm::dvec3& v, const glm::dvec3& l,
                bool l_at_infinity) {
    if (!follows_shading_normals(mesh, root.triangle)) return 0;
    const SolverTriangle& t = mesh.triangles[root.triangle];
    return det_sign(t, make_receiver_query(mesh, t, v, l, l_at_infinity), root.uv);
}

bool on_piece(const BoundaryMesh& mesh, const TracedPiece& x, double t, const Connection& root, int sign, double slack,
              double closeness) {
    if (t < x.t_min - slack || t > x.t_max + slack || x.nodes.empty()) return false;
    size_t i = 0;
    while (i + 1 < x.nodes.size() && x.nodes[i + 1].t < t) ++i;
    const PieceNode& a = x.nodes[i];
    const PieceNode& b = x.nodes[std::min(i + 1, x.nodes.size() - 1)];
    if (root.flat) return a.c.triangle == root.triangle || b.c.triangle == root.triangle;
    if (sign != x.sign) return false;
    const double f = b.t > a.t ? std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
    const glm::dvec3 p = a.c.p + f * (b.c.p - a.c.p);
    const double tol = std::max(glm::length(b.c.p - a.c.p), closeness * mesh.triangles[root.triangle].radius);
    return glm::length(root.p - p) <= tol;
}

bool same_piece(const BoundaryMesh& mesh, const TracedPiece& x, const TracedPiece& y, double slack) {
    if (x.sign != y.sign || x.nodes.empty() || y.nodes.empty()) return false;
    // One range inside the other (a trace that stopped early covers part of its piece), not merely overlapping:
    // distinct pieces of one branch can overlap in t near a fold (a bubble's end, and the piece beyond the short
    // piece of the other branch that joins them), and merging them drops one's credit.
    const bool x_holds_y = x.t_min - slack <= y.t_min && y.t_max <= x.t_max + slack;
    const bool y_holds_x = y.t_min - slack <= x.t_min && x.t_max <= y.t_max + slack;
    if (!x_holds_y && !y_holds_x) return false;
    // The overlap (never empty once one range holds the other).
    const double lo = std::max(x.t_min, y.t_min) - slack, hi = std::min(x.t_max, y.t_max) + slack;
    const double t = 0.5 * (lo + hi);
    // y's position at t (its nodes interpolated, clamped to its ends) as a root, compared with x by on_piece.
    size_t i = 0;
    while (i + 1 < y.nodes.size() && y.nodes[i + 1].t < t) ++i;
    const PieceNode& a = y.nodes[i];
    const PieceNode& b = y.nodes[std::min(i + 1, y.nodes.size() - 1)];
    const double f = b.t > a.t ? std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
    Connection at = f < 0.5 ? a.c : b.c;
    at.p = a.c.p + f * (b.c.p - a.c.p);
    return on_piece(mesh, x, std::clamp(t, x.t_min, x.t_max), at, y.sign, 0.0) ||
           on_piece(mesh, x, t, at, y.sign, slack);
}

FoldChain trace_fold_chain(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t,
                           const Connection& root, int sign, const SolverOptions& o, const TraceOptions& to,
                           bool follow_folds, std::vector<TracedPiece>& found, HalfPiece& half,
                           const std::function<HalfIntegral(const HalfPiece&)>& on_half, SolverStats& stats) {
    struct Pending {
        double t;
        Connection root;
        int sign;
    };
    std::vector<Pending> chain{{t, root, sign}};
    FoldChain out;
    for (size_t w = 0; w < chain.size(); ++w) {
        const Pending cur = chain[w];
        if (w > 0) {
            bool dup = false;
            for (const TracedPiece& x : found) dup = dup || on_piece(mesh, x, cur.t, cur.root, cur.sign);
            if (dup) continue;
        }
        TracedPiece x;
        x.sign = cur.sign;
        for (int direction : {-1, 1}) {
            trace_half_piece(mesh, line, l, cur.t, cur.root, direction, o, to, half, stats);
            const HalfIntegral h = on_half(half);
            out.value += h.value, out.error += h.error;
            if (direction < 0) {
                x.t_min = half.t_end;
                x.nodes.assign(half.nodes.rbegin(), half.nodes.rend());
            } else {
                x.t_max = half.t_end;
                x.nodes.insert(x.nodes.end(), half.nodes.begin() + 1, half.nodes.end());
            }
            Pending next;
            if (follow_folds && cur.sign != 0 &&
                find_fold_partner(mesh, line, l, half, cur.sign, o, next.t, next.root, stats, to.kink_partners)) {
                next.sign = -cur.sign;
                if (chain.size() < k_max_chain) chain.push_back(next);
                else ++stats.chains_cut;
            }
        }
        out.t_min = std::min(out.t_min, x.t_min), out.t_max = std::max(out.t_max, x.t_max);
        ++out.pieces;
        found.push_back(std::move(x));
    }
    return out;
}

double fitted_panel_weight(double x) {
    x = std::clamp(x, -40.0, 40.0);
    if (std::abs(x) < 0.5) {
        // B(x) = Σ xⁿ/(n + 2)!, n = 0…8: the tail is below 0.5⁹/11! = 5e-11.
        double term = 0.5, sum = 0.5;
        for (int n = 1; n <= 8; ++n) term *= x / (n + 2), sum += term;
        return sum;
    }
    return (std::expm1(x) - x) / (x * x);
}

namespace {

/// One fitted panel of channel-wise values fa → fb, length h in the rule's variable, transmittance rate σ over the
/// panel's t-extent dt (signed: t_b − t_a).
glm::dvec3 fitted_panel(double h, const glm::dvec3& fa, const glm::dvec3& fb, const glm::dvec3& sigma, double dt) {
    glm::dvec3 r;
    for (int k = 0; k < 3; ++k) {
        const double x = sigma[k] * dt;
        r[k] = h * (fa[k] * fitted_panel_weight(-x) + fb[k] * fitted_panel_weight(x));
    }
    return r;
}

/// ∫₀^Δ f·e^{−σ s} ds: the value f held over an edge's partial panel, decaying with the transmittance.
glm::dvec3 held_panel(double delta, const glm::dvec3& f, const glm::dvec3& sigma) {
    glm::dvec3 r;
    for (int k = 0; k < 3; ++k) {
        const double x = std::min(sigma[k] * delta, 40.0);
        // (1 − e^{−x})/x = Σ (−x)ⁿ/(n + 1)! below 0.5 (as fitted_panel_weight), closed form above.
        double w;
        if (x < 0.5) {
            double term = 1.0;
            w = 1.0;
            for (int n = 1; n <= 8; ++n) term *= -x / (n + 1), w += term;
        } else {
            w = -std::expm1(-x) / x;
        }
        r[k] = delta * f[k] * w;
    }
    return r;
}

}  // namespace

glm::dvec3 integrate_half_piece(const std::vector<double>& t, const std::vector<glm::dvec3>& value, double t_end,
                                PieceEnd end, int stride, const glm::dvec3& sigma) {
    const size_t n = std::min(t.size(), value.size());
    if (n == 0) return glm::dvec3(0.0);
    // The nodes used: 0, stride, 2·stride, …, and always the last.
    std::vector<size_t> idx;
    for (size_t i = 0; i < n; i += size_t(std::max(stride, 1))) idx.push_back(i);
    if (idx.back() != n - 1) idx.push_back(n - 1);
    glm::dvec3 sum(0.0);
    if (end != PieceEnd::vanished) {
        for (size_t k = 1; k < idx.size(); ++k) {
            const double dt = t[idx[k]] - t[idx[k - 1]];
            sum += fitted_panel(std::abs(dt), value[idx[k - 1]], value[idx[k]], sigma, dt);
        }
        // To an edge: the last value held over the last, partial panel (the contribution jumps there).
        if (end == PieceEnd::edge) sum += held_panel(std::abs(t_end - t[n - 1]), value[n - 1], sigma);
        return sum;
    }
    // To a vanished end (a fold: value ∝ |t − t_f|^(−1/2)): t = t_end ∓ u², dt = 2u du, g = 2u·value is finite.
    // The panels in u are fitted to the transmittance between their nodes' t as well.
    std::vector<double> u(idx.size());
    std::vector<glm::dvec3> g(idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
        u[k] = std::sqrt(std::abs(t_end - t[idx[k]]));
        g[k] = 2.0 * u[k] * value[idx[k]];
    }
    for (size_t k = 1; k < idx.size(); ++k)
        sum += fitted_panel(std::abs(u[k - 1] - u[k]), g[k - 1], g[k], sigma, t[idx[k]] - t[idx[k - 1]]);
    const size_t m = idx.size() - 1;
    glm::dvec3 g0 = g[m];
    if (m >= 1 && u[m - 1] > u[m]) g0 = g[m] + (g[m] - g[m - 1]) * (u[m] / (u[m - 1] - u[m]));
    g0 = glm::clamp(g0, glm::dvec3(0.0), 2.0 * g[m]);  // a fold's g is nearly constant near u = 0
    sum += 0.5 * u[m] * (g[m] + g0);
    return sum;
}

glm::dvec3 integrate_half_piece_corrected(const std::vector<double>& t, const std::vector<glm::dvec3>& value,
                                          double t_end, PieceEnd end, glm::dvec3* error, const glm::dvec3& sigma) {
    const glm::dvec3 fine = integrate_half_piece(t, value, t_end, end, 1, sigma);
    const glm::dvec3 coarse = integrate_half_piece(t, value, t_end, end, 2, sigma);
    if (error) *error = glm::abs(fine - coarse);
    return glm::max(fine + (fine - coarse) / 3.0, glm::dvec3(0.0));
}

glm::dvec3 integrate_piece_corrected(const std::vector<double>& t, const std::vector<glm::dvec3>& value, double t_min,
                                     PieceEnd end_lo, double t_max, PieceEnd end_hi, glm::dvec3* error,
                                     const glm::dvec3& sigma) {
    if (t.empty()) return glm::dvec3(0.0);
    const double middle = 0.5 * (t.front() + t.back());
    size_t m = 0;
    for (size_t i = 1; i < t.size(); ++i)
        if (std::abs(t[i] - middle) < std::abs(t[m] - middle)) m = i;
    const std::vector<double> t_down(t.rend() - 1 - m, t.rend()), t_up(t.begin() + m, t.end());
    const std::vector<glm::dvec3> v_down(value.rend() - 1 - m, value.rend()), v_up(value.begin() + m, value.end());
    glm::dvec3 e_down(0.0), e_up(0.0);
    const glm::dvec3 out = integrate_half_piece_corrected(t_down, v_down, t_min, end_lo, &e_down, sigma) +
                           integrate_half_piece_corrected(t_up, v_up, t_max, end_hi, &e_up, sigma);
    if (error) *error = e_down + e_up;
    return out;
}

}  // namespace snell::solver
