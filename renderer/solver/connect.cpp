// The per-receiver query: tree traversal with culling in the measured order (method.md §6.6, §7.5), one-triangle
// solves, de-duplication, then effective distance and Fresnel for each accepted root (§9.1).
#include "solver/connect.h"

#include "core/optics.h"
#include "solver/cull.h"
#include "solver/fused_cull.h"
#include "solver/effective_distance.h"
#include "solver/triangle_solve.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snell::solver {

namespace {

struct Query {
    const BoundaryMesh& mesh;
    const SolverOptions& o;
    SolverStats& stats;
    CullFrame frame;
    TriangleQuery tq;
    bool index_matched;
    bool scalar;               ///< index-matched or light at infinity: the scalar culls of cull.h, not
                               ///< the fused ones (whose spindle is the segment V–L's)
    std::vector<Root>& roots;  ///< per-thread scratch, cleared per query (no allocation per query)
    std::vector<uint32_t>& root_triangle;
    FusedCull fused;
};

/// The spot-cone cull (cull.h), after the refraction culls: counted in SolverStats::spot_culled.
bool spot_culls(Query& q, const glm::dvec3& center, double radius) {
    if (!q.frame.spot || !cull_spot_cone(q.frame, center, radius)) return false;
    ++q.stats.spot_culled;
    return true;
}

/// Per-triangle culls (fused_cull.h): plane sidedness, critical-angle cone, H-cone, exact spindle; then the spot cone.
bool refraction_culls_pass(Query& q, const SolverTriangle& t) {
    if (q.index_matched) {
        if (q.o.cull_sidedness && cull_plane_sidedness(q.frame, t)) return ++q.stats.triangles_culled[0], false;
        return true;
    }
    if (q.scalar) {
        // The fused order (§6.6): plane sidedness, H-cone, spindle, critical angle.
        if (q.o.cull_sidedness && cull_plane_sidedness(q.frame, t)) return ++q.stats.triangles_culled[0], false;
        const SphereView sv = view_sphere(q.frame, t.center, t.radius);
        if (q.o.cull_hcone && cull_half_vector_cone(q.frame, sv, t.cone)) return ++q.stats.triangles_culled[1], false;
        if (q.o.cull_spindle && cull_spindle_exact(q.frame, t.center, t.radius))
            return ++q.stats.triangles_culled[2], false;
        if (q.o.cull_critical && cull_critical_angle(q.frame, sv, t.cone)) return ++q.stats.triangles_culled[3], false;
        return true;
    }
    switch (cull_triangle_fused(q.fused, t)) {
    case Culled::none: return true;
    case Culled::plane: ++q.stats.triangles_culled[0]; break;
    case Culled::hcone: ++q.stats.triangles_culled[1]; break;
    case Culled::spindle: ++q.stats.triangles_culled[2]; break;
    default: ++q.stats.triangles_culled[3]; break;
    }
    return false;
}

bool triangle_survives(Query& q, const SolverTriangle& t) {
    ++q.stats.triangles_tested;
    if (t.sliver) return false;
    return refraction_culls_pass(q, t) && !spot_culls(q, t.center, t.radius);
}

/// One node test in the counters: visited, and culled by which test.
void count_node(SolverStats& stats, Culled c) {
    ++stats.nodes_visited;
    switch (c) {
    case Culled::none: break;
    case Culled::sidedness: ++stats.nodes_culled[0]; break;
    case Culled::critical: ++stats.nodes_culled[1]; break;
    case Culled::spindle: ++stats.nodes_culled[2]; break;
    default: ++stats.nodes_culled[3]; break;
    }
}

/// Node culls (fused_cull.h): the spindle's capsule, the slab, cone sidedness, critical angle, the spindle's cone,
/// H-cone; then the spot cone. The traversal below runs the same tests two nodes at a time (cull_node_fused2).
bool node_passes_culls(Query& q, const PnNode& n) {
    if (q.index_matched) {
        SphereView sv = view_sphere(q.frame, n.center, n.radius);
        if (q.o.cull_sidedness && cull_cone_sidedness(sv, n.cone)) return ++q.stats.nodes_culled[0], false;
        // Zero-width spindle: the straight segment itself (a ray from V along ω_L for a light at infinity: the segment
        // to V + 2(|C − V| + r)ω_L holds every point of the ray within r of C).
        const glm::dvec3 far = q.frame.l_at_infinity
                                   ? q.frame.v + 2 * (glm::length(n.center - q.frame.v) + n.radius) * q.frame.l
                                   : q.frame.l;
        return !(q.o.cull_spindle && point_segment_distance(n.center, q.frame.v, far) > n.radius * (1 + 1e-12));
    }
    if (q.scalar) {
        // The fused order (§6.6): cone sidedness, critical angle, spindle, H-cone.
        const SphereView sv = view_sphere(q.frame, n.center, n.radius);
        if (q.o.cull_sidedness && cull_cone_sidedness(sv, n.cone)) return ++q.stats.nodes_culled[0], false;
        if (q.o.cull_critical && cull_critical_angle(q.frame, sv, n.cone)) return ++q.stats.nodes_culled[1], false;
        if (q.o.cull_spindle && cull_spindle_node(q.frame, sv, n.center, n.radius))
            return ++q.stats.nodes_culled[2], false;
        if (q.o.cull_hcone && cull_half_vector_cone(q.frame, sv, n.cone)) return ++q.stats.nodes_culled[3], false;
        return true;
    }
    switch (cull_node_fused(q.fused, n)) {
    case Culled::none: return true;
    case Culled::sidedness: ++q.stats.nodes_culled[0]; break;
    case Culled::critical: ++q.stats.nodes_culled[1]; break;
    case Culled::spindle: ++q.stats.nodes_culled[2]; break;
    default: ++q.stats.nodes_culled[3]; break;
    }
    return false;
}

bool node_survives(Query& q, const PnNode& n) {
    ++q.stats.nodes_visited;
    return node_passes_culls(q, n) && !spot_culls(q, n.center, n.radius);
}

/// Solves triangle `index`, which has passed the culls.
void solve_survivor(Query& q, uint32_t index) {
    const SolverTriangle& t = q.mesh.triangles[index];
    size_t before = q.roots.size();
    if (q.index_matched) {
        ++q.stats.triangles_solved;
        glm::dvec3 p;
        if (!segment_hits_plane(t, q.tq.v, q.tq.l, p, q.tq.l_at_infinity)) return;
        glm::dvec2 uv = barycentrics(t, p);
        double beta = band_width(q.tq, p);
        if (!inside_owned(t, uv, beta)) return;
        for (const Root& r : q.roots)
            if (glm::length(r.p - p) <= 2 * beta) return void(++q.stats.duplicates_merged);
        q.roots.push_back({p, uv, true});
    } else {
        solve_triangle(t, q.tq, q.o, q.roots, q.stats);
    }
    while (q.root_triangle.size() < q.roots.size()) q.root_triangle.push_back(index);
    (void)before;
}

void solve(Query& q, uint32_t index) {
    if (triangle_survives(q, q.mesh.triangles[index])) solve_survivor(q, index);
}

/// The triangles of a leaf, culled four at a time (cull_triangle_fused4) and solved in order.
void solve_leaf(Query& q, const PnNode& n) {
    if (q.scalar || n.count > 4) {
        for (uint32_t t = n.first; t < n.first + n.count; ++t) solve(q, t);
        return;
    }
    const SolverTriangle* lanes[4];
    for (uint32_t i = 0; i < 4; ++i) lanes[i] = &q.mesh.triangles[n.first + std::min(i, n.count - 1)];
    Culled verdict[4];
    cull_triangle_fused4(q.fused, lanes, verdict);
    for (uint32_t i = 0; i < n.count; ++i) {
        ++q.stats.triangles_tested;
        if (lanes[i]->sliver) continue;
        switch (verdict[i]) {
        case Culled::none:
            if (!spot_culls(q, lanes[i]->center, lanes[i]->radius)) solve_survivor(q, n.first + i);
            break;
        case Culled::plane: ++q.stats.triangles_culled[0]; break;
        case Culled::hcone: ++q.stats.triangles_culled[1]; break;
        case Culled::spindle: ++q.stats.triangles_culled[2]; break;
        default: ++q.stats.triangles_culled[3]; break;
        }
    }
}

}  // namespace

// Whether the point lies inside is left to the half-open ownership test (§4.7): rejecting slightly
// negative barycentrics here left gaps at shared vertices and edges, where rounding put the hit outside every
// incident triangle (tests/solver/hard_cases_geometry_test.cpp, RootsOnSharedEdges).
bool segment_hits_plane(const SolverTriangle& t, const glm::dvec3& v, const glm::dvec3& l, glm::dvec3& p,
                        bool l_at_infinity) {
    glm::dvec3 d = light_offset(l, l_at_infinity, v), e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    glm::dvec3 pv = glm::cross(d, e2);
    double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-300) return false;
    glm::dvec3 tv = v - t.p0;
    glm::dvec3 qv = glm::cross(tv, e1);
    double s = glm::dot(e2, qv) / det;
    if (!(s > 0 && (s < 1 || l_at_infinity))) return false;
    p = v + s * d;
    return true;
}

bool build_connection(const BoundaryMesh& mesh, uint32_t triangle, const Root& r, const glm::dvec3& v,
                      const glm::dvec3& l, const SolverOptions& o, Connection& c, SolverStats& stats,
                      bool l_at_infinity) {
    const SolverTriangle& t = mesh.triangles[triangle];
    const double eta = mesh.eta;
    const double eps_len = tol::length_rel * mesh.scale;
    const bool index_matched = std::abs(eta - 1.0) < tol::index_matched;
    c = Connection{};
    c.p = r.p;
    c.uv = r.uv;
    c.triangle = triangle;
    c.scene_triangle = t.scene_triangle;
    c.flat = t.flat;
    c.certified = r.certified;
    c.n_g = t.ng;
    c.n_s = t.flat ? t.ng : glm::normalize((1.0 - r.uv.x - r.uv.y) * t.n0 + r.uv.x * t.n1 + r.uv.y * t.n2);
    // The receiver the root was solved for: V pushed under this triangle's plane when it lies on it (§10).
    glm::dvec3 to_v = effective_receiver(t, v, eps_len) - r.p, to_l = light_offset(l, l_at_infinity, r.p);
    c.d_v = glm::length(to_v), c.d_l = l_at_infinity ? std::numeric_limits<double>::infinity() : glm::length(to_l);
    if (!(c.d_v > eps_len) || !(c.d_l > eps_len)) return false;
    c.w_v = to_v / c.d_v, c.w_l = l_at_infinity ? l : to_l / c.d_l;
    c.cos_l = glm::dot(c.w_l, c.n_s);
    c.cos_v = -glm::dot(c.w_v, c.n_s);
    if (!(c.cos_l > tol::grazing) || !(c.cos_v > 0)) return false;  // grazing: T → 0 and D → ∞ (§8.5)
    c.transmittance = fresnel_transmittance_connection(c.cos_l, c.cos_v, eta);
    if (l_at_infinity) {
        // D∞ (method.md §8.4, derived in effective_distance.cpp); a straight beam keeps its cross-section, D∞ = 1.
        if (index_matched) c.D = 1.0;
        else if (t.flat) c.D = effective_distance_flat_at_infinity(c.cos_l, c.cos_v, eta);
        else c.D = effective_distance_ray_differential_at_infinity(t, r.p, c.w_v, c.w_l, c.d_v, eta);
        // No clamp: d_eff_min is a distance, and a beam has none (solver_types.h).
        return c.D > 0 && std::isfinite(c.D);
    }
    if (index_matched) c.D = (c.d_v + c.d_l) * (c.d_v + c.d_l);
    else if (t.flat) c.D = effective_distance_flat(c.d_v, c.d_l, c.cos_l, c.cos_v, eta);
    else c.D = effective_distance_ray_differential(t, r.p, c.w_v, c.w_l, c.d_v, c.d_l, eta);
    if (!(c.D > 0) || !std::isfinite(c.D)) return false;
    double floor = eta * eta * o.d_eff_min * o.d_eff_min;
    if (o.d_eff_min > 0 && c.D < floor) {
        c.D = floor;
        ++stats.clamped;
    }
    return true;
}

void find_connections(const BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& l, const SolverOptions& o,
                      std::vector<Connection>& out, SolverStats& stats, bool l_at_infinity, const SpotCone* spot) {
    out.clear();
    ++stats.queries;
    if (mesh.triangles.empty()) return;
    thread_local std::vector<Root> roots;
    thread_local std::vector<uint32_t> root_triangle;
    roots.clear(), root_triangle.clear();
    const bool index_matched = std::abs(mesh.eta - 1.0) < tol::index_matched;
    Query q{mesh,
            o,
            stats,
            make_cull_frame(v, l, mesh.eta, l_at_infinity),
            {},
            index_matched,
            index_matched || l_at_infinity,
            roots,
            root_triangle,
            {}};
    if (!q.scalar) q.fused = make_fused_cull(q.frame, o);
    q.tq.v = v, q.tq.l = l, q.tq.eta = mesh.eta;
    q.tq.l_at_infinity = l_at_infinity;
    q.tq.sigma = mesh.eta > 1 ? 1.0 : -1.0;
    q.tq.eps_len = tol::length_rel * mesh.scale;
    if (spot && !l_at_infinity) set_spot_cone(q.frame, *spot, q.tq.eps_len);
    if (!l_at_infinity && glm::length(l - v) < q.tq.eps_len) return;

    if (!o.use_tree) {
        for (uint32_t t = 0; t < mesh.triangles.size(); ++t) solve(q, t);
    } else {
        // Depth first, left before right, each node tested once: expanding an inner node tests its two children
        // together (fused_cull.h's two-lane test) and pushes the survivors, right first. The nodes and triangles
        // visited, their order, and the counters are those of testing each node when popped.
        uint32_t stack[64];
        int sp = 0;
        if (node_survives(q, mesh.nodes[0])) stack[sp++] = 0;
        while (sp > 0) {
            const PnNode& n = mesh.nodes[stack[--sp]];
            if (n.leaf()) {
                solve_leaf(q, n);
                continue;
            }
            if (sp + 7 > 64) {            // room for eight pushes after three more pops
                ++stats.stack_overflows;  // counted, never silent; trees are ~log2(n/4) deep
                continue;
            }
            if (q.scalar) {
                const bool keep_left = node_survives(q, mesh.nodes[n.left]),
                           keep_right = node_survives(q, mesh.nodes[n.right]);
                if (keep_right) stack[sp++] = n.right;
                if (keep_left) stack[sp++] = n.left;
                continue;
            }
            // With more inner nodes under this one, expand up to four at once (their children in four-lane passes,
            // independent of each other): the deepest one's children are pushed first, so this node's subtree is
            // still visited before the next one's, as when each is expanded in turn.
            if (sp > 0 && !mesh.nodes[stack[sp - 1]].leaf()) {
                const PnNode* expand[4] = {&n, nullptr, nullptr, nullptr};
                int count = 1;
                while (count < 4 && sp > 0 && !mesh.nodes[stack[sp - 1]].leaf())
                    expand[count++] = &mesh.nodes[stack[--sp]];
                const PnNode* lanes[8];
                uint32_t ids[8];
                for (int j = 0; j < count; ++j) {
                    lanes[2 * j] = &mesh.nodes[expand[j]->left], lanes[2 * j + 1] = &mesh.nodes[expand[j]->right];
                    ids[2 * j] = expand[j]->left, ids[2 * j + 1] = expand[j]->right;
                }
                Culled verdict[8];
                cull_node_fused4(q.fused, lanes, verdict);
                if (count == 3) cull_node_fused2(q.fused, *lanes[4], *lanes[5], verdict + 4);
                if (count == 4) cull_node_fused4(q.fused, lanes + 4, verdict + 4);
                for (int i = 0; i < 2 * count; ++i) {
                    count_node(stats, verdict[i]);
                    if (verdict[i] == Culled::none && spot_culls(q, lanes[i]->center, lanes[i]->radius))
                        verdict[i] = Culled::spot;
                }
                for (int i = 2 * count - 1; i >= 0; --i)
                    if (verdict[i] == Culled::none) stack[sp++] = ids[i];
                continue;
            }
            Culled verdict[2];
            cull_node_fused2(q.fused, mesh.nodes[n.left], mesh.nodes[n.right], verdict);
            count_node(stats, verdict[0]);
            count_node(stats, verdict[1]);
            for (int i = 0; i < 2; ++i) {
                const PnNode& child = mesh.nodes[i == 0 ? n.left : n.right];
                if (verdict[i] == Culled::none && spot_culls(q, child.center, child.radius)) verdict[i] = Culled::spot;
            }
            if (verdict[1] == Culled::none) stack[sp++] = n.right;
            if (verdict[0] == Culled::none) stack[sp++] = n.left;
        }
    }

    for (size_t i = 0; i < q.roots.size(); ++i) {
        Connection c;
        if (!build_connection(mesh, q.root_triangle[i], q.roots[i], v, l, o, c, stats, l_at_infinity)) continue;
        if (out.size() >= k_max_connections) {
            ++stats.root_overflows;
            continue;
        }
        out.push_back(c);
    }
    stats.roots += out.size();
}

}  // namespace snell::solver
