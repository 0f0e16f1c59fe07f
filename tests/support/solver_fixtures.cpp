// Test support for the solver (see solver_fixtures.h).
#include "tests/support/solver_fixtures.h"

#include "core/math.h"
#include "core/optics.h"
#include "solver/connect.h"
#include "solver/solver_types.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace snell::test {

Scene boundary_scene(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                     const std::vector<glm::uvec3>& triangles, double eta) {
    Scene s;
    s.source = "in-memory";
    s.positions = positions;
    s.normals = normals;
    s.triangles = triangles;
    Material m;
    m.name = "medium";
    m.kind = SurfaceKind::boundary;
    s.materials.push_back(m);
    s.triangle_material.assign(triangles.size(), 0);
    s.triangle_medium.assign(triangles.size(), 0);
    Medium med;
    med.name = "medium";
    med.int_ior = eta;
    s.media.push_back(med);
    Boundary b;
    b.name = "boundary";
    b.triangle_count = uint32_t(triangles.size());
    s.boundaries.push_back(b);
    return s;
}

Scene geodesic_sphere_scene(int n, double eta, bool smooth_normals,
                            const std::function<double(const glm::dvec3&)>& radius) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<glm::dvec3> ico = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    const int faces[20][3] = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                              {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                              {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    std::map<std::array<int64_t, 3>, uint32_t> index;  // weld by quantised direction
    std::vector<glm::dvec3> dirs;
    std::vector<glm::uvec3> tris;
    auto vertex = [&](const glm::dvec3& p) {
        glm::dvec3 d = glm::normalize(p);
        std::array<int64_t, 3> key{int64_t(std::llround(d.x * 1e9)), int64_t(std::llround(d.y * 1e9)),
                                   int64_t(std::llround(d.z * 1e9))};
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        uint32_t id = uint32_t(dirs.size());
        dirs.push_back(d);
        index[key] = id;
        return id;
    };
    for (const auto& f : faces) {
        glm::dvec3 a = ico[size_t(f[0])], b = ico[size_t(f[1])], c = ico[size_t(f[2])];
        auto at = [&](int i, int j) { return a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n); };
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n - i; ++j) {
                tris.push_back({vertex(at(i, j)), vertex(at(i + 1, j)), vertex(at(i, j + 1))});
                if (i + j < n - 1)
                    tris.push_back({vertex(at(i + 1, j)), vertex(at(i + 1, j + 1)), vertex(at(i, j + 1))});
            }
    }
    std::vector<glm::vec3> pos(dirs.size()), nrm(dirs.size());
    std::vector<glm::dvec3> acc(dirs.size(), glm::dvec3(0.0));
    for (size_t i = 0; i < dirs.size(); ++i) pos[i] = glm::vec3(dirs[i] * (radius ? radius(dirs[i]) : 1.0));
    for (const auto& tr : tris) {
        glm::dvec3 p0(pos[tr.x]), p1(pos[tr.y]), p2(pos[tr.z]);
        glm::dvec3 c = glm::cross(p1 - p0, p2 - p0);  // area-weighted
        for (int k = 0; k < 3; ++k) acc[tr[k]] += c;
    }
    for (size_t i = 0; i < dirs.size(); ++i) nrm[i] = glm::vec3(radius ? glm::normalize(acc[i]) : dirs[i]);
    if (!smooth_normals) {
        // Unweld: one vertex per corner with the facet normal.
        std::vector<glm::vec3> p2, n2;
        std::vector<glm::uvec3> t2;
        for (const auto& tr : tris) {
            glm::vec3 ng = glm::normalize(glm::cross(pos[tr.y] - pos[tr.x], pos[tr.z] - pos[tr.x]));
            uint32_t base = uint32_t(p2.size());
            for (int k = 0; k < 3; ++k) p2.push_back(pos[tr[k]]), n2.push_back(ng);
            t2.push_back({base, base + 1, base + 2});
        }
        return boundary_scene(p2, n2, t2, eta);
    }
    return boundary_scene(pos, nrm, tris, eta);
}

double bumpy_radius(const glm::dvec3& d) {
    // Low-frequency spherical bumps; the range is about 9.33–10.62 like W09's mesh.
    double b = 0.35 * std::sin(3.0 * d.x + 1.0) * std::cos(2.0 * d.y) + 0.25 * std::sin(4.0 * d.z + 2.0 * d.x) +
               0.15 * std::cos(5.0 * d.y - 3.0 * d.z);
    return 9.95 + b;
}

Scene bumpy_sphere_scene(double eta) { return geodesic_sphere_scene(22, eta, true, bumpy_radius); }

solver::SolverTriangle make_triangle(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                     const glm::dvec3* n0, const glm::dvec3* n1, const glm::dvec3* n2) {
    solver::SolverTriangle t;
    t.p0 = p0, t.p1 = p1, t.p2 = p2;
    t.ng = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    t.n0 = n0 ? glm::normalize(*n0) : t.ng;
    t.n1 = n1 ? glm::normalize(*n1) : t.ng;
    t.n2 = n2 ? glm::normalize(*n2) : t.ng;
    t.flat = !(n0 || n1 || n2);
    t.center = (p0 + p1 + p2) / 3.0;
    t.radius = std::max({glm::length(p0 - t.center), glm::length(p1 - t.center), glm::length(p2 - t.center)});
    t.cone.axis = glm::normalize(t.n0 + t.n1 + t.n2 + t.ng);
    auto ang = [](const glm::dvec3& a, const glm::dvec3& b) {
        return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
    };
    double angle =
        std::max({ang(t.cone.axis, t.n0), ang(t.cone.axis, t.n1), ang(t.cone.axis, t.n2), ang(t.cone.axis, t.ng)});
    t.cone.set(t.cone.axis, angle >= 0.5 * k_pi ? k_pi : angle);
    t.owns_edge = 7, t.owns_vertex = 7;
    return t;
}

solver::TriangleQuery make_query(const glm::dvec3& v, const glm::dvec3& l, double eta, double scale) {
    solver::TriangleQuery q;
    q.v = v, q.l = l, q.eta = eta;
    q.sigma = eta > 1 ? 1.0 : -1.0;
    q.eps_len = solver::tol::length_rel * scale;
    return q;
}

solver::BoundaryMesh triangle_mesh(const std::vector<solver::SolverTriangle>& triangles, double eta) {
    solver::BoundaryMesh mesh;
    mesh.eta = eta;
    mesh.triangles = triangles;
    solver::PnNode node;
    node.lo = glm::dvec3(1e300), node.hi = glm::dvec3(-1e300);
    for (const auto& t : triangles) {
        for (const glm::dvec3& p : {t.p0, t.p1, t.p2}) node.lo = glm::min(node.lo, p), node.hi = glm::max(node.hi, p);
        mesh.any_shading |= !t.flat;
    }
    node.center = 0.5 * (node.lo + node.hi);
    node.cone = triangles.front().cone;
    for (const auto& t : triangles) {
        node.cone = solver::cone_union(node.cone, t.cone);
        for (const glm::dvec3& p : {t.p0, t.p1, t.p2})
            node.radius = std::max(node.radius, glm::length(p - node.center));
    }
    node.first = 0, node.count = uint32_t(triangles.size());
    mesh.nodes.push_back(node);
    mesh.scale = glm::length(node.hi - node.lo);
    mesh.bound_center = node.center, mesh.bound_radius = node.radius;
    return mesh;
}

ShadingConfig random_shading_config(Rng& rng, double eta, double s_lo, double s_hi, double depth_lo, double depth_hi) {
    // Every draw is sequenced: C++ leaves the order of a call's arguments and of an expression's operands unspecified
    // (GCC evaluates these right to left, clang left to right), and the same seed gave the release (GCC) and sanitizer
    // (clang) builds different configurations. The order kept is GCC's, on which the recall tests were tuned.
    auto u = [&](double a, double b) { return a + (b - a) * rng.next_double(); };
    auto xy = [&](double x_lo, double x_hi, double y_lo, double y_hi) {
        double y = u(y_lo, y_hi), x = u(x_lo, x_hi);
        return glm::dvec3(x, y, 0);
    };
    glm::dvec3 p0 = xy(-0.6, -0.3, -0.6, -0.3), p1 = xy(0.3, 0.6, -0.5, -0.2), p2 = xy(-0.2, 0.2, 0.3, 0.6);
    double s = u(s_lo, s_hi);
    glm::dvec3 n[3];
    for (auto& ni : n) ni = glm::normalize(xy(-s, s, -s, s) + glm::dvec3(0, 0, 1));
    ShadingConfig c;
    c.t = make_triangle(p0, p1, p2, &n[0], &n[1], &n[2]);
    // Aim the straight segment V–L near the triangle: a target with barycentrics in [−0.2, 1.2], V below it
    // within 35° of −z, L above it within 75° of +z.
    double a = u(-0.2, 1.0), b = u(-0.2, 1.2 - a);
    glm::dvec3 target = p0 + a * (p1 - p0) + b * (p2 - p0);
    auto dir = [&](double cos_min, double zsign) {
        double z = u(cos_min, 1.0), phi = u(0.0, 2.0 * k_pi), r = std::sqrt(1 - z * z);
        return glm::dvec3(r * std::cos(phi), r * std::sin(phi), zsign * z);
    };
    glm::dvec3 w_v = dir(0.82, -1.0);
    glm::dvec3 v = target + u(depth_lo, depth_hi) * w_v;
    glm::dvec3 w_l = dir(0.26, 1.0);
    glm::dvec3 l = target + u(1, 10) * w_l;
    c.q = make_query(v, l, eta, 2.0);
    return c;
}

double snell_mismatch(const glm::dvec3& w_l, const glm::dvec3& w_v, const glm::dvec3& n, double eta) {
    glm::dvec3 d = -w_l;
    double cos_i = -glm::dot(d, n);
    if (!(cos_i > 0)) return std::numeric_limits<double>::infinity();
    double cos_t = 0;
    if (fresnel_dielectric(cos_i, 1.0, eta, cos_t) >= 1.0) return std::numeric_limits<double>::infinity();
    return glm::length(refract_direction(d, n, 1.0, eta, cos_t) - w_v);
}

std::vector<uint32_t> node_parents(const solver::BoundaryMesh& mesh) {
    std::vector<uint32_t> parent(mesh.nodes.size(), UINT32_MAX);
    for (uint32_t i = 0; i < mesh.nodes.size(); ++i)
        if (!mesh.nodes[i].leaf() && mesh.nodes.size() > 1)
            parent[mesh.nodes[i].left] = parent[mesh.nodes[i].right] = i;
    return parent;
}

std::vector<solver::Connection> connect(const solver::BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& l,
                                        const solver::SolverOptions& o, solver::SolverStats* stats) {
    std::vector<solver::Connection> out;
    solver::SolverStats local;
    solver::find_connections(mesh, v, l, o, out, stats ? *stats : local);
    return out;
}

solver::SolverOptions no_culling(solver::Oracle oracle) {
    solver::SolverOptions o;
    o.oracle = oracle;
    o.use_tree = false;
    o.cull_sidedness = o.cull_critical = o.cull_spindle = o.cull_hcone = false;
    return o;
}

bool finite(const solver::Connection& c) {
    return all_finite(c.p) && all_finite(c.w_v) && all_finite(c.w_l) && all_finite(c.n_s) && std::isfinite(c.D) &&
           std::isfinite(c.transmittance) && std::isfinite(c.d_v) && std::isfinite(c.d_l);
}

solver::SolverTriangle plane_triangle(bool shading, double half) {
    glm::dvec3 z(0, 0, 1);
    return shading ? make_triangle({-half, -half, 0}, {half, -half, 0}, {0, half, 0}, &z, &z, &z)
                   : make_triangle({-half, -half, 0}, {half, -half, 0}, {0, half, 0});
}

namespace {

/// The Snell residual, independent of the solver's half-vector form: refract the light's propagation direction
/// −w_l at P through N_s (index 1 → η) with core/optics and compare with w_v. Invalid under TIR.
bool snell_residual(const solver::SolverTriangle& t, const solver::TriangleQuery& q, const glm::dvec2& uv,
                    glm::dvec3& r) {
    glm::dvec3 p = t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0);
    glm::dvec3 n = (1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2;
    if (glm::length(n) < 1e-12) return false;
    n = glm::normalize(n);
    glm::dvec3 d = glm::normalize(p - q.l);  // propagation direction of the light arriving at P
    double cos_i = -glm::dot(d, n);
    if (cos_i <= 0) return false;  // arriving from inside: not a transmission from outside
    double cos_t = 0;
    if (fresnel_dielectric(cos_i, 1.0, q.eta, cos_t) >= 1.0) return false;
    glm::dvec3 refracted = refract_direction(d, n, 1.0, q.eta, cos_t);
    r = refracted - glm::normalize(q.v - p);
    return true;
}

}  // namespace

std::vector<glm::dvec3> exhaustive_roots(const solver::SolverTriangle& t, const solver::TriangleQuery& q, int grid,
                                         double dedupe) {
    std::vector<glm::dvec3> roots;
    auto refine = [&](glm::dvec2 uv) {
        // Gauss–Newton with a central-difference Jacobian and step halving: slow, simple, independent.
        glm::dvec3 r;
        if (!snell_residual(t, q, uv, r)) return;
        for (int it = 0; it < 60 && glm::length(r) > 1e-13; ++it) {
            const double h = 1e-7;
            glm::dvec3 ru1, ru0, rv1, rv0;
            if (!snell_residual(t, q, uv + glm::dvec2(h, 0), ru1) ||
                !snell_residual(t, q, uv - glm::dvec2(h, 0), ru0) ||
                !snell_residual(t, q, uv + glm::dvec2(0, h), rv1) || !snell_residual(t, q, uv - glm::dvec2(0, h), rv0))
                return;
            glm::dvec3 ju = (ru1 - ru0) / (2 * h), jv = (rv1 - rv0) / (2 * h);
            double a = glm::dot(ju, ju), b = glm::dot(ju, jv), c = glm::dot(jv, jv), det = a * c - b * b;
            if (!(det > 1e-30)) return;
            double g1 = glm::dot(ju, r), g2 = glm::dot(jv, r);
            glm::dvec2 step(-(c * g1 - b * g2) / det, -(a * g2 - b * g1) / det);
            if (glm::length(step) > 0.25) step *= 0.25 / glm::length(step);
            bool improved = false;
            for (int k = 0; k < 30 && !improved; ++k, step *= 0.5) {
                glm::dvec3 rn;
                if (snell_residual(t, q, uv + step, rn) && glm::length(rn) < glm::length(r))
                    uv += step, r = rn, improved = true;
            }
            if (!improved) break;
        }
        if (!(glm::length(r) < 1e-9)) return;
        const double edge = 1e-9;  // roots this close to an edge are matched with tolerance by the callers
        if (uv.x < -edge || uv.y < -edge || uv.x + uv.y > 1 + edge) return;
        glm::dvec3 p = t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0);
        glm::dvec3 nt = (1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2;
        glm::dvec3 ns = glm::normalize(nt);
        bool sided = glm::dot(q.l - p, ns) > 0 && glm::dot(q.v - p, ns) < 0 && glm::dot(q.l - p, t.ng) > 0 &&
                     glm::dot(q.v - p, t.ng) < 0 && glm::dot(nt, t.ng) > 0;
        if (!sided) return;
        for (const auto& other : roots)
            if (glm::length(other - p) <= dedupe) return;
        roots.push_back(p);
    };
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid - i; ++j) {
            refine({(i + 1.0 / 3.0) / grid, (j + 1.0 / 3.0) / grid});
            if (i + j < grid - 1) refine({(i + 2.0 / 3.0) / grid, (j + 2.0 / 3.0) / grid});
        }
    refine(glm::dvec2(1.0 / 3.0));
    return roots;
}

RootMatch match_roots(const std::vector<glm::dvec3>& truth, const std::vector<glm::dvec3>& found, double tol) {
    RootMatch m;
    m.partner.assign(found.size(), -1);
    std::vector<int> owner(truth.size(), -1);  // the found root paired with each true root
    // Kuhn's augmenting paths: the sets are a handful of roots, so the O(V·E) search costs nothing.
    std::function<bool(size_t, std::vector<char>&)> augment = [&](size_t f, std::vector<char>& seen) {
        for (size_t k = 0; k < truth.size(); ++k) {
            if (seen[k] || !(glm::length(found[f] - truth[k]) <= tol)) continue;
            seen[k] = 1;
            if (owner[k] < 0 || augment(size_t(owner[k]), seen)) {
                owner[k] = int(f), m.partner[f] = int(k);
                return true;
            }
        }
        return false;
    };
    for (size_t f = 0; f < found.size(); ++f) {
        std::vector<char> seen(truth.size(), 0);
        m.matched += augment(f, seen);
    }
    m.missed = int(truth.size()) - m.matched;
    m.unmatched = int(found.size()) - m.matched;
    for (size_t f = 0; f < found.size(); ++f) {
        if (m.partner[f] >= 0) continue;
        bool near = false;
        for (const glm::dvec3& p : truth) near |= glm::length(found[f] - p) <= tol;
        m.duplicates += near;
    }
    return m;
}

void tally_recall(const solver::SolverTriangle& t, const solver::TriangleQuery& q,
                  const std::vector<solver::Oracle>& oracles, RecallTally* tallies) {
    // 1e-6: both sides converge to |residual| ≤ 1e-9 on unit-size triangles, i.e. positions to ~1e-9, and true
    // roots closer than 1e-6 to each other are beyond what either side resolves (exhaustive_roots dedupes at 1e-7).
    const double tol = 1e-6;
    std::vector<glm::dvec3> truth = exhaustive_roots(t, q, 12, 1e-7);
    std::vector<std::vector<glm::dvec3>> found(oracles.size());
    bool unknown = false;
    for (size_t k = 0; k < oracles.size(); ++k) {
        solver::SolverOptions o;
        o.oracle = oracles[k];
        std::vector<solver::Root> roots;
        solver::SolverStats stats;
        solver::solve_triangle(t, q, o, roots, stats);
        for (const solver::Root& r : roots) found[k].push_back(r.p);
        RootMatch m = match_roots(truth, found[k], tol);
        unknown |= m.unmatched > m.duplicates;
    }
    if (unknown) {
        // A solver root unknown to grid 12: a root grid 64 confirms is true (the coarse grid missed it).
        for (const glm::dvec3& p : exhaustive_roots(t, q, 64, 1e-7)) {
            bool known = false;
            for (const glm::dvec3& r : truth) known |= glm::length(r - p) <= tol;
            if (!known) truth.push_back(p);
        }
    }
    for (size_t k = 0; k < oracles.size(); ++k) {
        RecallTally& tally = tallies[k];
        RootMatch m = match_roots(truth, found[k], tol);
        ++tally.configs;
        tally.truth_roots += int(truth.size());
        tally.multi += truth.size() > 1;
        tally.found += m.matched;
        tally.missed += m.missed;
        tally.spurious += m.unmatched;
        tally.duplicates += m.duplicates;
        for (const glm::dvec3& p : found[k]) tally.nan += !all_finite(p);
        if (m.missed > 0 && std::getenv("SNELL_SOLVER_VERBOSE")) {
            std::printf("missed %d of %zu roots (found %zu), oracle %d, eta %g V (%g %g %g) L (%g %g %g)\n", m.missed,
                        truth.size(), found[k].size(), int(oracles[k]), q.eta, q.v.x, q.v.y, q.v.z, q.l.x, q.l.y,
                        q.l.z);
            std::printf("  normals (%g %g %g) (%g %g %g) (%g %g %g) p0 (%g %g) p1 (%g %g) p2 (%g %g)\n", t.n0.x, t.n0.y,
                        t.n0.z, t.n1.x, t.n1.y, t.n1.z, t.n2.x, t.n2.y, t.n2.z, t.p0.x, t.p0.y, t.p1.x, t.p1.y, t.p2.x,
                        t.p2.y);
        }
    }
}

/// The shading normal a root at P needs: N_s ∥ −(η w_v + w_l) for η > 1 and ∥ +(η w_v + w_l) for η < 1
/// (tangential Snell, η w_v,t + w_l,t = 0, with N_s towards the light).
glm::dvec3 required_normal(const glm::dvec3& p, const glm::dvec3& v, const glm::dvec3& l, double eta) {
    glm::dvec3 h = eta * glm::normalize(v - p) + glm::normalize(l - p);
    return glm::normalize(eta > 1 ? -h : h);
}

/// A shading triangle with two roots at barycentrics b1 and b2 by construction. The interpolated normal
/// Ñ(u, v) = (1 − u − v) n0 + u n1 + v n2 is affine, so Ñ(b1) = s1 N(b1), Ñ(b2) = s2 N(b2) and
/// Ñ(b3) = s3 m3 (m3: the needed normal at b3 tilted, so b3 is no root) fix the vertex normals linearly in s;
/// Newton on s makes them unit (make_triangle normalises them, which would otherwise move the roots).
/// Returns false when that Newton fails.
bool constructed_pair(const glm::dvec3& v, const glm::dvec3& l, double eta, const glm::dvec2 b[3], double tilt,
                      solver::SolverTriangle& t) {
    const glm::dvec3 p0(-0.6, -0.5, 0), p1(0.6, -0.5, 0), p2(0, 0.6, 0);  // unit size, as the recall sets
    auto at = [&](const glm::dvec2& uv) { return p0 + uv.x * (p1 - p0) + uv.y * (p2 - p0); };
    glm::dvec3 m[3];
    for (int i = 0; i < 3; ++i) m[i] = required_normal(at(b[i]), v, l, eta);
    m[2] = glm::normalize(m[2] + glm::dvec3(tilt, -0.5 * tilt, 0));
    // Rows [1 − u − v, u, v] of the control points: vertex normals = W · (s_i m_i) with W its inverse.
    glm::dmat3 a(0.0);
    for (int i = 0; i < 3; ++i) a[0][i] = 1 - b[i].x - b[i].y, a[1][i] = b[i].x, a[2][i] = b[i].y;
    glm::dmat3 w = glm::inverse(a);  // column-major: w[col][row]; n_k = Σ_i w[i][k] s_i m_i
    glm::dvec3 s(1.0), n[3];
    for (int it = 0; it < 50; ++it) {
        for (int k = 0; k < 3; ++k) n[k] = w[0][k] * s[0] * m[0] + w[1][k] * s[1] * m[1] + w[2][k] * s[2] * m[2];
        glm::dvec3 f(glm::dot(n[0], n[0]) - 1, glm::dot(n[1], n[1]) - 1, glm::dot(n[2], n[2]) - 1);
        if (glm::length(f) < 1e-15) break;
        glm::dmat3 j(0.0);  // j[i][k] = ∂f_k/∂s_i
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) j[i][k] = 2 * glm::dot(n[k], w[i][k] * m[i]);
        s -= glm::inverse(j) * f;
    }
    for (int k = 0; k < 3; ++k)
        if (!(std::abs(glm::length(n[k]) - 1) < 1e-12) || n[k].z <= 0.05) return false;
    t = make_triangle(p0, p1, p2, &n[0], &n[1], &n[2]);
    return true;
}

}  // namespace snell::test
