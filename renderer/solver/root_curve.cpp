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

} // namespace

void trace_half_piece(const BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t0,
                      const Connection& start, int direction, const SolverOptions& o, const TraceOptions& to,
                      HalfPiece& out, SolverStats& stats) {
    const bool index_matched = std::abs(mesh.eta - 1.0) < tol::index_matched;
    uint32_t tri_index = start.triangle;
    const bool shading = !mesh.triangles[tri_index].flat && !index_matched;
    const double len = std::max(line.t_hi - line.t_lo, 0.0);
    const double bound = direction > 0 ? line.t_hi : line.t_lo;
    out.nodes.clear();
    out.nodes.push_back({t0, start});
    ++stats.pieces_traced;
    int sign0 = 0;
    if (shading) sign0 = det_sign(mesh.triangles[tri_index], make_query(mesh, mesh.triangles[tri_index], line.at(t0), l), start.uv);

    double t = t0, t_prev = t0, h = to.first_step * len;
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
        // Predict P linearly in t (world space), find the triangle holding the prediction, solve there.
        const glm::dvec3 p_pred = have_prev ? p + (p - p_prev) * ((t_try - t) / (t - t_prev)) : p;
        uint32_t cand = tri_index;
        glm::dvec2 uv_pred = uv;
        if (shading) cand = locate(mesh, tri_index, p_pred, uv_pred);
        Probe pr = probe(mesh, mesh.triangles[cand], line.at(t_try), l, uv_pred, stats);
        // Gauss–Newton may land just outside the predicted triangle: relocate once from where it landed.
        if (shading && pr.converged && !pr.inside) {
            glm::dvec2 uv2;
            uint32_t c2 = locate(mesh, cand, pr.p, uv2);
            if (c2 != cand) {
                Probe p2 = probe(mesh, mesh.triangles[c2], line.at(t_try), l, uv2, stats);
                if (p2.converged) pr = p2, cand = c2;
            }
        }
        // The same root: near the prediction (relative to how far it moved on the last step) and on the same side
        // of any fold. A root of another branch or another part of the surface is not this piece.
        const double radius = mesh.triangles[cand].radius;
        const bool same = pr.converged &&
                          (!shading || (pr.sign == sign0 && glm::length(pr.p - p_pred) <= std::max(0.2 * radius, 2.0 * glm::length(p - p_prev))));
        if (same && pr.inside) {
            Connection c;
            if (build_connection(mesh, cand, Root{pr.p, pr.uv, true}, line.at(t_try), l, o, c, stats)) {
                out.nodes.push_back({t_try, c});
                ++stats.piece_nodes;
                if (cand != tri_index) ++stats.piece_crossings;
                // Step control on the irradiance (1/D) and, for flat triangles, on the distance to the edges.
                double change = std::abs(c.D / D - 1.0);
                if (!shading) change = std::max(change, glm::length(pr.uv - uv) / to.target_move);
                t_prev = t, p_prev = p;
                t = t_try, p = pr.p, uv = pr.uv, D = c.D, tri_index = cand;
                have_prev = true;
                h = std::min(to.max_step * len, step * std::clamp(to.target_change / std::max(change, 1e-12), 0.5, 2.0));
                continue;
            }
        } else if (same && !shading) {
            // A flat triangle's root left it across an edge between t and t_try: the barycentric is smooth in t over
            // a step of at most ~2·target_move, so its linear zero is the crossing to O(step²). (With shading normals
            // the root goes on in the neighbour, found above; where there is none the bracketing below ends it.)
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
