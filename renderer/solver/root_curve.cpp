// Following one root along the receiver line and integrating over its piece (root_curve.h).
#include "solver/root_curve.h"

#include "solver/connect.h"
#include "solver/triangle_solve.h"

#include <algorithm>
#include <cmath>

namespace snell::solver {

namespace {

/// The root of one triangle near a predicted (u, v), for one receiver.
struct Probe {
    bool converged = false;  ///< a root of the (extended) triangle's system was found near the prediction
    bool inside = false;     ///< and it lies in the triangle (half-open ownership)
    glm::dvec2 uv{0.0};
    glm::dvec3 p{0.0};
    int sign = 0;            ///< sign of det(BᵀJ) (shading normals), 0 for flat and index-matched triangles
};

int det_sign(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv) {
    double det = 0;
    if (!projected_jacobian_det(t, q, uv, det)) return 0;
    return det > 0 ? 1 : det < 0 ? -1 : 0;
}

TriangleQuery make_query(const BoundaryMesh& mesh, const SolverTriangle& t, const glm::dvec3& v, const glm::dvec3& l) {
    TriangleQuery q;
    q.l = l, q.eta = mesh.eta;
    q.sigma = mesh.eta > 1 ? 1.0 : -1.0;
    q.eps_len = tol::length_rel * mesh.scale;
    q.v = effective_receiver(t, v, q.eps_len);  // as solve_triangle sees it (§10)
    return q;
}

Probe probe(const BoundaryMesh& mesh, const SolverTriangle& t, const glm::dvec3& v, const glm::dvec3& l,
            const glm::dvec2& predicted, SolverStats& stats) {
    Probe pr;
    const TriangleQuery q = make_query(mesh, t, v, l);
    if (std::abs(mesh.eta - 1.0) < tol::index_matched) {
        if (!segment_hits_plane(t, v, l, pr.p)) return pr;
        pr.uv = barycentrics(t, pr.p);
    } else if (t.flat) {
        uint32_t iterations = 0;
        bool ok = solve_flat_plane(t, q, pr.p, iterations);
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

/// Fraction s ∈ [0, 1] of the step from `in` (inside) to `out` (outside) where the first barycentric crosses 0.
double edge_crossing(const glm::dvec2& in, const glm::dvec2& out) {
    const double w_in[3] = {1.0 - in.x - in.y, in.x, in.y};
    const double w_out[3] = {1.0 - out.x - out.y, out.x, out.y};
    double s = 1.0;
    for (int i = 0; i < 3; ++i) {
        if (!(w_out[i] < 0)) continue;
        double a = std::max(w_in[i], 0.0);
        s = std::min(s, a / (a - w_out[i]));
    }
    return std::clamp(s, 0.0, 1.0);
}

/// Triangles a followed root may cross within one step (near a vertex it passes several).
constexpr int k_hops = 4;

/// Which edge the root leaves by: the barycentric that crosses 0 first on the step from `in` to `out` (−1: none).
int crossed_edge(const glm::dvec2& in, const glm::dvec2& out) {
    const double w_in[3] = {1.0 - in.x - in.y, in.x, in.y};
    const double w_out[3] = {1.0 - out.x - out.y, out.x, out.y};
    int edge = -1;
    double s = 2.0;
    for (int i = 0; i < 3; ++i) {
        if (!(w_out[i] < 0)) continue;
        double a = std::max(w_in[i], 0.0), si = a / (a - w_out[i]);
        if (si < s) s = si, edge = i;
    }
    return edge;
}

} // namespace

void trace_half_piece(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t0,
                      const Connection& start, int direction, const SolverOptions& o, const TraceOptions& to,
                      HalfPiece& out, SolverStats& stats) {
    const bool index_matched = std::abs(mesh.eta - 1.0) < tol::index_matched;
    uint32_t tri_index = start.triangle;
    const SolverTriangle* tri = &mesh.triangles[tri_index];
    const bool shading = !tri->flat && !index_matched;
    const double len = std::max(line.t_hi - line.t_lo, 0.0);
    const double bound = direction > 0 ? line.t_hi : line.t_lo;
    out.nodes.clear();
    out.nodes.push_back({t0, start});
    ++stats.pieces_traced;
    int sign0 = 0;
    if (shading) sign0 = det_sign(*tri, make_query(mesh, *tri, line.at(t0), l), start.uv);

    double t = t0, t_prev = t0, h = to.first_step * len;
    glm::dvec2 uv = start.uv, uv_prev = start.uv;
    bool have_prev = false;
    auto accept = [&](double t_new, const Probe& pr) {
        Connection c;
        if (!build_connection(mesh, tri_index, Root{pr.p, pr.uv, true}, line.at(t_new), l, o, c, stats)) return false;
        out.nodes.push_back({t_new, c});
        ++stats.piece_nodes;
        return true;
    };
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
        glm::dvec2 predicted = have_prev ? uv + (uv - uv_prev) * ((t_try - t) / (t - t_prev)) : uv;
        Probe pr = probe(mesh, *tri, line.at(t_try), l, predicted, stats);
        // The same root: near the prediction (relative to how far it moved on the last step) and on the same side
        // of any fold. A root of another branch or another part of the triangle is not this piece.
        const double last_move = have_prev ? glm::length(uv - uv_prev) : 0.0;
        bool same = pr.converged &&
                    (!shading || (pr.sign == sign0 && glm::length(pr.uv - predicted) <= std::max(0.1, 2.0 * last_move)));
        if (same && pr.inside) {
            const glm::dvec2 before = uv;
            if (accept(t_try, pr)) {
                uv_prev = uv, t_prev = t;
                uv = pr.uv, t = t_try;
                have_prev = true;
                double move = glm::length(pr.uv - before);
                h = std::min(to.max_step * len, step * std::clamp(to.target_move / std::max(move, 1e-12), 0.5, 2.0));
                continue;
            }
        } else if (same) {
            // Left the triangle across an edge between t and t_try. With shading normals the root goes on in the
            // neighbour (the normals are continuous there): the piece follows it when the neighbour has the root
            // at t_try on the same side of the fold. Otherwise the piece ends at the edge, where the barycentric is
            // smooth in t over a step of at most ~2·target_move, so its linear zero is the crossing to O(step²).
            // Near a vertex the root may pass through several triangles in one step: walk up to k_hops of them.
            bool crossed = false;
            if (shading) {
                glm::dvec2 from = uv, to_uv = pr.uv;
                glm::dvec3 p_out = pr.p;
                const SolverTriangle* cur = tri;
                for (int hop = 0; hop < k_hops && !crossed; ++hop) {
                    const int edge = crossed_edge(from, to_uv);
                    const uint32_t nb = edge >= 0 ? cur->neighbor[edge] : UINT32_MAX;
                    if (nb == UINT32_MAX || mesh.triangles[nb].flat) break;
                    const SolverTriangle& next = mesh.triangles[nb];
                    Probe pn = probe(mesh, next, line.at(t_try), l, barycentrics(next, p_out), stats);
                    if (!pn.converged || pn.sign != sign0) break;
                    if (!pn.inside) {  // on through the next edge of that triangle
                        from = barycentrics(next, cur == tri ? tri->p0 + uv.x * (tri->p1 - tri->p0) + uv.y * (tri->p2 - tri->p0) : p_out);
                        to_uv = pn.uv, p_out = pn.p, cur = &next;
                        continue;
                    }
                    const SolverTriangle* old_tri = tri;
                    const uint32_t old_index = tri_index;
                    tri = &next, tri_index = nb;
                    if (accept(t_try, pn)) {
                        ++stats.piece_crossings;
                        t_prev = t, t = t_try;
                        uv = uv_prev = pn.uv;
                        have_prev = false;  // the prediction restarts in the neighbour's barycentrics
                        crossed = true;
                    } else {
                        tri = old_tri, tri_index = old_index;
                        break;
                    }
                }
            }
            if (crossed) continue;
            out.end = PieceEnd::edge;
            out.t_end = t + direction * step * edge_crossing(uv, pr.uv);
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

glm::dvec3 integrate_half_piece(const std::vector<double>& t, const std::vector<glm::dvec3>& value, double t_end,
                                PieceEnd end, int stride) {
    const size_t n = std::min(t.size(), value.size());
    if (n == 0) return glm::dvec3(0.0);
    // The nodes used: 0, stride, 2·stride, …, and always the last.
    std::vector<size_t> idx;
    for (size_t i = 0; i < n; i += size_t(std::max(stride, 1))) idx.push_back(i);
    if (idx.back() != n - 1) idx.push_back(n - 1);
    glm::dvec3 sum(0.0);
    if (end != PieceEnd::vanished) {
        for (size_t k = 1; k < idx.size(); ++k)
            sum += 0.5 * std::abs(t[idx[k]] - t[idx[k - 1]]) * (value[idx[k]] + value[idx[k - 1]]);
        // To an edge: the last value held over the last, partial panel (the contribution jumps there).
        if (end == PieceEnd::edge) sum += std::abs(t_end - t[n - 1]) * value[n - 1];
        return sum;
    }
    // To a vanished end (a fold: value ∝ |t − t_f|^(−1/2)): t = t_end ∓ u², dt = 2u du, g = 2u·value is finite.
    std::vector<double> u(idx.size());
    std::vector<glm::dvec3> g(idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
        u[k] = std::sqrt(std::abs(t_end - t[idx[k]]));
        g[k] = 2.0 * u[k] * value[idx[k]];
    }
    for (size_t k = 1; k < idx.size(); ++k) sum += 0.5 * std::abs(u[k - 1] - u[k]) * (g[k] + g[k - 1]);
    const size_t m = idx.size() - 1;
    glm::dvec3 g0 = g[m];
    if (m >= 1 && u[m - 1] > u[m]) g0 = g[m] + (g[m] - g[m - 1]) * (u[m] / (u[m - 1] - u[m]));
    g0 = glm::clamp(g0, glm::dvec3(0.0), 2.0 * g[m]);  // a fold's g is nearly constant near u = 0
    sum += 0.5 * u[m] * (g[m] + g0);
    return sum;
}

} // namespace snell::solver
