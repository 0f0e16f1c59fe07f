// Roots on the arcs of an eye segment's root curve, found where they cross triangle edges (curve_search.h).
#include "solver/curve_search.h"

#include "solver/connect.h"
#include "solver/triangle_solve.h"

#include <algorithm>
#include <cmath>

namespace snell::solver {

using glm::dvec2;
using glm::dvec3;

LineResidual line_residual(const SolverTriangle& tri, double eta, const ReceiverLine& line, const dvec3& l,
                           const dvec2& uv) {
    LineResidual r;
    const dvec3 p = tri.p0 + uv.x * (tri.p1 - tri.p0) + uv.y * (tri.p2 - tri.p0);
    const dvec3 n_tilde = (1.0 - uv.x - uv.y) * tri.n0 + uv.x * tri.n1 + uv.y * tri.n2;
    const double n_len = glm::length(n_tilde);
    const dvec3 to_l = line.l_at_infinity ? l : l - p;
    const double l_len = glm::length(to_l);
    if (!(n_len > tol::small_vector) || !(l_len > 0)) return r;
    const dvec3 n = n_tilde / n_len, w_l = to_l / l_len;
    const double cos_l = glm::dot(w_l, n);
    if (!(cos_l > 0)) return r;  // the light behind the shading normal's plane
    // Snell about n: the tangential part of the propagation direction −w_L shrinks by 1/η, the rest points inwards
    // (η w_V + w_L is then parallel to n: the residual H + σN of triangle_solve.h vanishes).
    const dvec3 tangential = -(w_l - cos_l * n) / eta;
    const double cos2 = 1.0 - glm::dot(tangential, tangential);
    if (!(cos2 > 0)) return r;  // total internal reflection (η < 1)
    const dvec3 w_v = tangential - std::sqrt(cos2) * n;
    // The refracted ray P + s·w_V against the line O + t·d (|d| = 1): the nearest pair of parameters.
    const dvec3 rel = p - line.origin;
    const double a = glm::dot(w_v, line.dir), den = 1.0 - a * a;
    if (!(den > 1e-12)) return r;  // the ray runs along the line
    r.t = (glm::dot(rel, line.dir) - a * glm::dot(rel, w_v)) / den;
    r.s = r.t * a - glm::dot(rel, w_v);
    r.phi = glm::dot(rel, glm::cross(w_v, line.dir));
    r.valid = true;
    return r;
}

namespace {

/// A seed is kept where |det BᵀJ| is at least this share of |J_u|·|J_v| (the sine of the angle between the projected
/// columns, 0 at a fold), where its branch sign is still reliable. Small on purpose: the middle branches near a
/// cusp, the pieces the search exists for, lie near folds all along (one of 6·10⁻⁴ of its segment had 0.006).
constexpr double k_seed_fold_ratio = 1e-4;

/// How near (a share of the triangle's size) a seed must lie to a found piece to be skipped as on it
/// (trace_curve_pieces).
constexpr double k_seed_on_piece_closeness = 0.02;

/// Whether the light refracted by a sphere (centre c, radius r) with normals in `cone` can reach the line for some
/// t in [lo, hi], and if so the hull of those t (narrowed in place). The refracted directions lie within γ of the
/// central one w₀, so the beam lies in the cone of half-angle γ about w₀ whose apex sits r/sin γ behind c. γ = α + β/η
/// from the derivatives of Snell's law entering a denser medium (η > 1), which bound the angles along any path of
/// normals and incident directions that keeps the light in front: turning the normal turns w by at most as much (in
/// the plane of incidence by the factor 1 − cos θ_i/(η cos θ_t), out of it by |cos θ_t − cos θ_i/η|), turning the
/// incident direction by at most 1/η of it (in the plane cos θ_i/(η cos θ_t) ≤ 1/η, out of it 1/η); 2% margin for
/// rounding. It serves a heuristic search (a miss only leaves a piece to the anchors); for η ≤ 1, lights inside the
/// sphere and cones too wide to cull it keeps all.
bool beam_meets_line(const ReceiverLine& line, const dvec3& l, double eta, const dvec3& c, double r,
                     const NormalCone& cone, double& lo, double& hi) {
    if (eta <= 1.0 || cone.angle > 1.4) return true;
    dvec3 i0;
    double sin_b = 0, tan_b = 0;  // the light's angular radius β seen from c (tan β ≥ β bounds it)
    if (line.l_at_infinity) {
        i0 = -l;
    } else {
        const dvec3 dv = c - l;
        const double dist = glm::length(dv);
        if (dist <= 1.01 * r) return true;
        i0 = dv / dist, sin_b = r / dist, tan_b = sin_b / std::sqrt(1 - sin_b * sin_b);
    }
    // Sidedness: some normal of the cone must see the light in front (the angle from the axis to the light at most
    // π/2 + α + β; α + β < π/2 here, so in cosines: cos ≥ −sin(α + β)).
    const double cos_i = -glm::dot(i0, cone.axis);
    if (cos_i < -(cone.sin_angle * std::sqrt(1 - sin_b * sin_b) + cone.cos_angle * sin_b)) return false;
    if (!(cos_i > 0.05)) return true;  // grazing about the axis: no useful central direction
    const double mu = 1.0 / eta;
    const dvec3 tangential = mu * (i0 + cos_i * cone.axis);
    const double cos2 = 1.0 - glm::dot(tangential, tangential);
    if (!(cos2 > 0)) return true;
    const dvec3 w0 = glm::normalize(tangential - std::sqrt(cos2) * cone.axis);
    const double gamma = 1.02 * (tan_b / eta + cone.angle) + 1e-6;
    if (gamma > 1.4) return true;
    const double sin_g = std::sin(gamma), c2 = 1 - sin_g * sin_g;
    const dvec3 apex = c - w0 * (r / sin_g);
    const dvec3 D = line.origin - apex;
    const double p0 = glm::dot(D, w0), p1 = glm::dot(line.dir, w0), dd = glm::dot(D, line.dir);
    const double A2 = p1 * p1 - c2, B2 = 2.0 * (p0 * p1 - c2 * dd), C2 = p0 * p0 - c2 * glm::dot(D, D);
    auto inside = [&](double t) {
        const double g = p0 + p1 * t;
        return g >= 0 && (A2 * t + B2) * t + C2 >= 0;
    };
    // The line's points in the cone are bounded by the roots of the quadratic and of g: test the pieces of [lo, hi]
    // between them.
    double cut[6];
    int n = 0;
    cut[n++] = lo;
    if (std::abs(A2) > 1e-14) {
        const double disc = B2 * B2 - 4 * A2 * C2;
        if (disc >= 0) {
            const double sq = std::sqrt(disc);
            cut[n++] = (-B2 - sq) / (2 * A2), cut[n++] = (-B2 + sq) / (2 * A2);
        }
    } else if (std::abs(B2) > 1e-300) {
        cut[n++] = -C2 / B2;
    }
    if (std::abs(p1) > 1e-300) cut[n++] = -p0 / p1;
    cut[n++] = hi;
    std::sort(cut, cut + n);
    double new_lo = 1e300, new_hi = -1e300;
    for (int k = 0; k + 1 < n; ++k) {
        const double a = std::clamp(cut[k], lo, hi), b = std::clamp(cut[k + 1], lo, hi);
        if (b < a) continue;
        if (inside(0.5 * (a + b)) || inside(a) || inside(b)) new_lo = std::min(new_lo, a), new_hi = std::max(new_hi, b);
    }
    if (new_hi < new_lo) return false;
    lo = new_lo, hi = new_hi;
    return true;
}

/// The seed at a point `uv` of triangle `index`'s edge `edge` where φ vanishes: its receiver, owner (this triangle
/// or the neighbour across the edge, by the half-open ownership test) and branch sign. False when the meeting point
/// lies behind P or off the segment, no triangle owns it, or it is next to a fold.
bool edge_seed(const BoundaryMesh& mesh, uint32_t index, int edge, const ReceiverLine& line, const dvec3& l,
               const dvec2& uv, CurveSeed& seed) {
    const SolverTriangle& tri = mesh.triangles[index];
    const LineResidual r = line_residual(tri, mesh.eta, line, l, uv);
    if (!r.valid || !(r.s > 0) || !(r.t > line.t_lo) || !(r.t < line.t_hi)) return false;
    const dvec3 v = line.at(r.t);
    const dvec3 p = tri.p0 + uv.x * (tri.p1 - tri.p0) + uv.y * (tri.p2 - tri.p0);
    for (uint32_t owner : {index, tri.neighbor[edge]}) {
        if (owner == UINT32_MAX || !follows_shading_normals(mesh, owner)) continue;
        const SolverTriangle& t = mesh.triangles[owner];
        const TriangleQuery q = make_receiver_query(mesh, t, v, l, line.l_at_infinity);
        const dvec2 at = owner == index ? uv : barycentrics(t, p);
        if (!inside_owned(t, at, band_width(q, p))) continue;
        const Residual res = evaluate_residual(t, q, at);
        if (!res.valid) return false;
        dvec3 ju, jv;
        residual_jacobian(t, q, res, ju, jv);
        double det = 0;
        if (!projected_jacobian_det(t, q, at, det) ||
            !(std::abs(det) > k_seed_fold_ratio * glm::length(ju) * glm::length(jv)))
            return false;
        seed.t = r.t, seed.triangle = owner, seed.uv = at, seed.p = p, seed.sign = det > 0 ? 1 : -1;
        return true;
    }
    return false;
}

/// The curve seeds on the edges triangle `index` owns (find_curve_seeds).
void triangle_curve_seeds(const BoundaryMesh& mesh, uint32_t index, const ReceiverLine& line, const dvec3& l,
                          std::vector<CurveSeed>& out, SolverStats& stats) {
    const SolverTriangle& tri = mesh.triangles[index];
    // Vertex i and the midpoint of edge i (the edge opposite vertex i).
    static const dvec2 vertex[3] = {{0, 0}, {1, 0}, {0, 1}};
    static const dvec2 midpoint[3] = {{0.5, 0.5}, {0, 0.5}, {0.5, 0}};
    LineResidual at_vertex[3], at_mid[3];
    bool have_vertex[3] = {false, false, false};
    for (int edge = 0; edge < 3; ++edge) {
        // Each edge is searched once, by its owner (an edge on the mesh's border by its one triangle).
        if (!((tri.owns_edge >> edge) & 1) && tri.neighbor[edge] != UINT32_MAX) continue;
        const int i = (edge + 1) % 3, j = (edge + 2) % 3;
        for (int k : {i, j})
            if (!have_vertex[k]) at_vertex[k] = line_residual(tri, mesh.eta, line, l, vertex[k]), have_vertex[k] = true;
        at_mid[edge] = line_residual(tri, mesh.eta, line, l, midpoint[edge]);
        const dvec2 ends[3] = {vertex[i], midpoint[edge], vertex[j]};
        const LineResidual* value[3] = {&at_vertex[i], &at_mid[edge], &at_vertex[j]};
        for (int half = 0; half < 2; ++half) {
            const LineResidual &ra = *value[half], &rb = *value[half + 1];
            if (!ra.valid || !rb.valid || (ra.phi > 0) == (rb.phi > 0)) continue;
            // Illinois regula falsi on the sub-edge's parameter, to 1e-11 of the edge (the seed is then a root to
            // about that; the trace polishes it).
            const dvec2 from = ends[half], step = ends[half + 1] - ends[half];
            double a = 0, fa = ra.phi, b = 1, fb = rb.phi;
            int kept = 0;
            bool ok = true;
            for (int it = 0; it < 60 && b - a > 1e-11; ++it) {
                const double m = std::clamp((a * fb - b * fa) / (fb - fa), a, b);
                const LineResidual r = line_residual(tri, mesh.eta, line, l, from + m * step);
                if (!r.valid) {
                    ok = false;
                    break;
                }
                if (r.phi == 0) {
                    a = b = m;
                    break;
                }
                if ((r.phi > 0) == (fb > 0)) {
                    b = m, fb = r.phi;
                    if (kept == -1) fa /= 2;
                    kept = -1;
                } else {
                    a = m, fa = r.phi;
                    if (kept == 1) fb /= 2;
                    kept = 1;
                }
            }
            CurveSeed seed;
            if (ok &&
                edge_seed(mesh, index, edge, line, l, from + (std::abs(fa) < std::abs(fb) ? a : b) * step, seed)) {
                out.push_back(seed);
                ++stats.curve_seeds;
            }
        }
    }
}

}  // namespace

void find_curve_seeds(const BoundaryMesh& mesh, const ReceiverLine& line, const dvec3& l, std::vector<CurveSeed>& out,
                      SolverStats& stats) {
    out.clear();
    // Only shading-normal triangles have folds, whose short pieces carry integrals that do not shrink with their
    // length (a flat piece ends at edges, with bounded values); index-matched boundaries bend no light.
    if (mesh.nodes.empty() || !mesh.any_shading || std::abs(mesh.eta - 1.0) < tol::index_matched) return;
    struct Item {
        uint32_t node;
        double lo, hi;
    };
    Item stack[64];
    int sp = 0;
    double lo = line.t_lo, hi = line.t_hi;
    ++stats.curve_nodes;
    if (beam_meets_line(line, l, mesh.eta, mesh.nodes[0].center, mesh.nodes[0].radius, mesh.nodes[0].cone, lo, hi))
        stack[sp++] = {0, lo, hi};
    while (sp > 0) {
        const Item it = stack[--sp];
        const PnNode& n = mesh.nodes[it.node];
        if (n.leaf()) {
            for (uint32_t k = n.first; k < n.first + n.count; ++k) {
                const SolverTriangle& tri = mesh.triangles[k];
                if (tri.sliver || !follows_shading_normals(mesh, k)) continue;
                double a = it.lo, b = it.hi;
                if (!beam_meets_line(line, l, mesh.eta, tri.center, tri.radius, tri.cone, a, b)) continue;
                ++stats.curve_triangles;
                triangle_curve_seeds(mesh, k, line, l, out, stats);
            }
            continue;
        }
        for (uint32_t child : {n.right, n.left}) {
            const PnNode& ch = mesh.nodes[child];
            double a = it.lo, b = it.hi;
            ++stats.curve_nodes;
            if (!beam_meets_line(line, l, mesh.eta, ch.center, ch.radius, ch.cone, a, b)) continue;
            if (sp < 64) stack[sp++] = {child, a, b};
            else ++stats.stack_overflows;  // counted, never silent (trees are ~log2(n/4) deep)
        }
    }
}

bool complete_curve_seed(const BoundaryMesh& mesh, const ReceiverLine& line, const dvec3& l, const SolverOptions& o,
                         const CurveSeed& seed, Connection& root, SolverStats& stats) {
    const SolverTriangle& t = mesh.triangles[seed.triangle];
    const dvec3 v = line.at(seed.t);
    const TriangleQuery q = make_receiver_query(mesh, t, v, l, line.l_at_infinity);
    dvec2 uv = seed.uv;
    if (!gauss_newton(t, q, uv, 0.25, stats) || !accept_root(t, q, uv, stats)) return false;
    if (glm::length(uv - seed.uv) > 1e-3) return false;  // converged to another root
    Root r;
    r.uv = uv;
    r.p = t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0);
    if (!inside_owned(t, uv, band_width(q, r.p))) return false;
    return build_connection(mesh, seed.triangle, r, v, l, o, root, stats, line.l_at_infinity);
}

CurvePieces trace_curve_pieces(const BoundaryMesh& mesh, const ReceiverLine& line, const dvec3& l,
                               const SolverOptions& o, const TraceOptions& to, const std::vector<CurveSeed>& seeds,
                               double slack, const NodeValue& value, const dvec3& sigma,
                               std::vector<TracedPiece>& found, SolverStats& stats) {
    TraceOptions chain_options = to;
    chain_options.kink_partners = true;  // credited with 1: no entry bias (TraceOptions::kink_partners)
    CurvePieces out;
    std::vector<dvec3> credit(found.size(), dvec3(0.0));  // what each piece of `found` added (pieces found before: 0)
    struct Half {
        std::vector<double> t;
        std::vector<dvec3> value;
        double t_end;
        PieceEnd end;
    };
    std::vector<Half> halves;
    HalfPiece scratch;
    for (const CurveSeed& seed : seeds) {
        // Looked up before it is polished (most seeds lie on a piece an earlier seed followed).
        Connection root;
        root.p = seed.p, root.uv = seed.uv, root.triangle = seed.triangle, root.flat = false;
        bool known = false;
        // Closer than on_piece's default: the end of a piece next to a seed's own piece (the same branch, across an
        // edge or a kink) lies within a quarter triangle of it, and the default skipped the seed (a spike of the bumpy
        // sphere, CurveSearch.FindsThePiecesBornAtKinksAndNextToOtherPieces). A seed on a found piece that this misses
        // is traced again and merged after (same_piece): time, not bias.
        for (const TracedPiece& x : found)
            known = known || on_piece(mesh, x, seed.t, root, seed.sign, slack, k_seed_on_piece_closeness);
        if (known || !complete_curve_seed(mesh, line, l, o, seed, root, stats)) continue;
        const int sign = branch_sign(mesh, root, line.at(seed.t), l, line.l_at_infinity);
        if (sign != seed.sign) continue;  // the polished root on the other branch: next to a fold
        const size_t before = found.size();
        halves.clear();
        trace_fold_chain(
            mesh, line, l, seed.t, root, sign, o, chain_options, true, found, scratch,
            [&](const HalfPiece& half) {
                Half h{{}, {}, half.t_end, half.end};
                for (const PieceNode& n : half.nodes) h.t.push_back(n.t), h.value.push_back(value(n));
                halves.push_back(std::move(h));
                return HalfIntegral{};  // integrated whole below
            },
            stats);
        std::vector<TracedPiece> added(std::make_move_iterator(found.begin() + before),
                                       std::make_move_iterator(found.end()));
        found.resize(before);
        for (size_t k = 0; k < added.size(); ++k) {
            // The whole piece's nodes in ascending t (the downward half reversed, then the upward one).
            const Half &down = halves[2 * k], &up = halves[2 * k + 1];
            std::vector<double> ts(down.t.rbegin(), down.t.rend());
            std::vector<dvec3> vs(down.value.rbegin(), down.value.rend());
            ts.insert(ts.end(), up.t.begin() + 1, up.t.end());
            vs.insert(vs.end(), up.value.begin() + 1, up.value.end());
            dvec3 error(0.0);
            const dvec3 v = integrate_piece_corrected(ts, vs, down.t_end, down.end, up.t_end, up.end, &error, sigma);
            size_t j = 0;
            while (j < found.size() && !same_piece(mesh, found[j], added[k], slack)) ++j;
            if (j == found.size()) {
                found.push_back(std::move(added[k]));
                credit.push_back(v);
                out.value += v, out.error += error;
                ++stats.curve_pieces;
                continue;
            }
            ++stats.curve_retraced;
            if (added[k].t_max - added[k].t_min > found[j].t_max - found[j].t_min) {
                out.value += v - credit[j];
                credit[j] = v;
                found[j] = std::move(added[k]);
            }
        }
    }
    return out;
}

}  // namespace snell::solver
