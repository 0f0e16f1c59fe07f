// find_connections on whole meshes: the analytic-sphere limit, conservative culling (tree walk and ablations),
// the bumpy-sphere funnel and roots per receiver of method.md §6.6, and oracle agreement.
#include "core/math.h"
#include "core/optics.h"
#include "core/rng.h"
#include "solver/connect.h"
#include "solver/cull.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace snell {

namespace {

using solver::Connection;
using solver::SolverOptions;

const glm::dvec3 k_w09_light(157.0, -2.585, 90.35);

using test::connect;

// Random draws are sequenced explicitly, never two in one call's arguments or one expression's operands: C++ leaves
// their order unspecified (GCC evaluates these right to left, clang left to right), so the same seed gave the
// release (GCC) and sanitizer (clang) builds different sets. The order kept is GCC's, on which the sets were tuned.
glm::dvec3 in_ball(Rng& rng, double radius) {
    for (;;) {
        double z = 2 * rng.next_double() - 1, y = 2 * rng.next_double() - 1, x = 2 * rng.next_double() - 1;
        glm::dvec3 p(x, y, z);
        if (glm::dot(p, p) <= 1) return radius * p;
    }
}

glm::dvec3 on_sphere(Rng& rng) {
    double z = 2 * rng.next_double() - 1, phi = 2 * k_pi * rng.next_double(), r = std::sqrt(1 - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
}

std::vector<glm::dvec3> positions(const std::vector<Connection>& cs) {
    std::vector<glm::dvec3> p;
    for (const Connection& c : cs) p.push_back(c.p);
    return p;
}

/// Two connection sets are the same when they pair up one to one within `tol` (a maximum matching: a connection
/// returned twice cannot stand in for one that is missing, whatever the sizes).
bool same_set(const std::vector<Connection>& a, const std::vector<Connection>& b, double tol) {
    test::RootMatch m = test::match_roots(positions(a), positions(b), tol);
    return m.missed == 0 && m.unmatched == 0;
}

/// The refraction roots on the exact unit sphere (radial normal): V, L and O span a plane holding every root, and
/// there the roots are the zeros of the tangential half-vector (η w_v + w_l)·T(φ) on the circle (stationary points
/// of η|V − P| + |P − L|), kept where L sees P (L above the tangent plane).
struct SphereRoot {
    glm::dvec3 p;
    double phi;
};
std::vector<SphereRoot> analytic_sphere_roots(const glm::dvec3& v, const glm::dvec3& l, double eta) {
    glm::dvec3 e1 = glm::normalize(v), e2 = l - glm::dot(l, e1) * e1;
    e2 = glm::normalize(e2);
    auto point = [&](double phi) { return std::cos(phi) * e1 + std::sin(phi) * e2; };
    auto g = [&](double phi) {
        glm::dvec3 p = point(phi), tangent = -std::sin(phi) * e1 + std::cos(phi) * e2;
        return glm::dot(eta * glm::normalize(v - p) + glm::normalize(l - p), tangent);
    };
    std::vector<SphereRoot> out;
    const int cells = 20000;  // roots closer than 3e-4 rad would be missed; such configurations are excluded
    double a = 0, ga = g(0);
    for (int i = 1; i <= cells; ++i) {
        double b = 2 * k_pi * i / cells, gb = g(b);
        if ((ga < 0) != (gb < 0)) {
            double lo = a, hi = b, glo = ga;
            for (int k = 0; k < 100; ++k) {
                double m = 0.5 * (lo + hi), gm = g(m);
                if ((gm < 0) == (glo < 0)) lo = m, glo = gm;
                else hi = m;
            }
            double phi = 0.5 * (lo + hi);
            glm::dvec3 p = point(phi);
            bool transmits = glm::dot(eta * glm::normalize(v - p) + glm::normalize(l - p), p) < 0;
            if (transmits && glm::dot(l - p, p) > 0) out.push_back({p, phi});
        }
        a = b, ga = gb;
    }
    return out;
}

/// D at a root on the exact unit sphere by a backward refract-and-propagate trace (as in effective_distance_test):
/// rays from V tilted by ±ε around −w_v, exit through the sphere, refract through its radial normal, go d_L.
double analytic_sphere_D(const glm::dvec3& v, const glm::dvec3& p, const glm::dvec3& l, double eta) {
    glm::dvec3 w_v = glm::normalize(v - p), w_l = glm::normalize(l - p);
    double d_l = glm::length(l - p), cos_l = glm::dot(w_l, p);
    const double eps = 1e-5 * cos_l;  // see ShadingRayDifferentialMatchesRefractAndPropagateTrace
    glm::dvec3 u[2], delta[2];
    orthonormal_basis(w_v, u[0], u[1]);
    for (int k = 0; k < 2; ++k) {
        glm::dvec3 q[2];
        for (int s = 0; s < 2; ++s) {
            glm::dvec3 d = glm::normalize(-w_v + (s == 0 ? eps : -eps) * u[k]);
            double b = glm::dot(v, d), t = -b + std::sqrt(b * b - glm::dot(v, v) + 1);
            glm::dvec3 hit = v + t * d, n = glm::normalize(hit);
            double cos_t = 0;
            fresnel_dielectric(glm::dot(d, n), eta, 1.0, cos_t);
            q[s] = hit + d_l * refract_direction(d, -n, eta, 1.0, cos_t);
        }
        glm::dvec3 dq = (q[0] - q[1]) / (2 * eps);
        delta[k] = dq - glm::dot(dq, w_l) * w_l;
    }
    return glm::length(glm::cross(delta[0], delta[1]));
}

}  // namespace

TEST(MeshQuery, AnalyticSphereLimit) {
    const double eta = 1.5;
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::geodesic_sphere_scene(32, eta, true), 0);
    ASSERT_GT(mesh.triangles.size(), 20000u);
    // The vertices lie on the unit sphere and their normals equal their positions, so Ñ(P) = P: inside each facet
    // N_s is exactly radial and a mesh root is the exact root for a concentric sphere of radius |P| ∈ [1 − s, 1],
    // s the largest sagitta (at a centroid). A well-conditioned root moves by a few s when the radius does.
    double sagitta = 0;
    for (const solver::SolverTriangle& t : mesh.triangles) sagitta = std::max(sagitta, 1 - glm::length(t.center));
    const double pos_tol = 10 * sagitta;
    Rng rng(32, 0, 5);
    int configs = 0, excluded = 0, roots = 0, d_compared = 0, multi = 0;
    double worst_pos = 0, worst_d = 0;
    for (int i = 0; i < 200; ++i) {
        glm::dvec3 v = in_ball(rng, 0.9), l_dir = on_sphere(rng), l = (1.2 + 8.8 * rng.next_double()) * l_dir;
        if (glm::length(v) < 0.05 || glm::length(glm::cross(glm::normalize(v), glm::normalize(l))) < 0.05) {
            ++excluded;  // O, V, L nearly collinear: the plane of the roots is ill-defined
            continue;
        }
        std::vector<SphereRoot> truth = analytic_sphere_roots(v, l, eta);
        // Near a fold (two roots close on the circle) or at grazing (cos θ_L small) the root count itself changes
        // within the tessellation error, so these configurations do not test the solver: count and skip them.
        bool ill_posed = false;
        for (size_t a = 0; a < truth.size(); ++a) {
            ill_posed |= glm::dot(glm::normalize(l - truth[a].p), truth[a].p) < 0.05;
            for (size_t b = a + 1; b < truth.size(); ++b) ill_posed |= std::abs(truth[a].phi - truth[b].phi) < 0.1;
        }
        if (ill_posed) {
            ++excluded;
            continue;
        }
        ++configs;
        std::vector<Connection> cs = connect(mesh, v, l, SolverOptions{});
        ASSERT_EQ(cs.size(), truth.size())
            << "V (" << v.x << ", " << v.y << ", " << v.z << ") L (" << l.x << ", " << l.y << ", " << l.z << ")";
        // Pair one-to-one (a root found twice must not stand in for a missed one). The kept roots are ≥ 0.1 rad
        // apart, far beyond pos_tol, so the pairing is unambiguous.
        std::vector<glm::dvec3> truth_p;
        for (const SphereRoot& r : truth) truth_p.push_back(r.p);
        test::RootMatch match = test::match_roots(truth_p, positions(cs), pos_tol);
        ASSERT_EQ(match.missed, 0) << "an analytic root has no connection of its own within " << pos_tol;
        multi += truth.size() > 1;
        for (size_t k = 0; k < cs.size(); ++k) {
            const SphereRoot& r = truth[size_t(match.partner[k])];
            const Connection* best = &cs[k];
            double err = glm::length(best->p - r.p);
            worst_pos = std::max(worst_pos, err);
            EXPECT_LT(err, pos_tol);
            // D within a few percent. The facet plane tilts from the tangent plane by up to α ≈ 0.02 rad (the
            // angle between N_g and the radial normal at a corner), which changes the cut dP of §8.3 by ~α tan θ_V
            // and the outgoing spread by ~α tan θ_L: 5% where cos θ_L ≥ 0.2 (measured worst 4.3%), 10% towards
            // grazing (measured worst 7.7% at cos θ_L = 0.135). Focusing roots (gain (d_V + d_L)²/D above 4)
            // amplify any error and are not compared.
            double d_true = analytic_sphere_D(v, r.p, l, eta);
            double gain = std::pow(glm::length(v - r.p) + glm::length(l - r.p), 2) / d_true;
            if (gain < 4) {
                worst_d = std::max(worst_d, std::abs(best->D / d_true - 1));
                EXPECT_NEAR(best->D / d_true, 1.0, best->cos_l >= 0.2 ? 0.05 : 0.10) << "cos θ_L " << best->cos_l;
                ++d_compared;
            }
            ++roots;
        }
    }
    std::printf("analytic sphere: %d configurations (%d excluded, %d with several roots), %d roots, sagitta %.2e, "
                "worst position error %.2e (tolerance %.2e), worst D error %.2f%% over %d roots\n",
                configs, excluded, multi, roots, sagitta, worst_pos, pos_tol, 100 * worst_d, d_compared);
    EXPECT_GT(configs, 180);  // exclusions must stay a small minority
    EXPECT_GE(multi, 5);      // receivers with several analytic roots must be exercised (measured 7)
    EXPECT_GT(roots, 120);    // about one in five receivers is in the sphere's refraction shadow
    EXPECT_GT(d_compared, roots / 2);
}

TEST(MeshQuery, CullingIsConservative) {
    // Brute force (no tree, no culls) decides which triangles hold roots; every such triangle must pass every
    // triangle test and every ancestor node every node test, and each ablation must return the same set.
    struct Case {
        const char* name;
        solver::BoundaryMesh mesh;
        double radius;  ///< receivers lie within 0.85·radius of the centre, lights at 1.5–10·radius
        int receivers;
        solver::Oracle oracle;
    };
    // The bumpy sphere uses the guaranteed oracle throughout: culling does not depend on the oracle, and the
    // brute force is ~1 s per receiver with it against ~12 s with the heuristic (which splits far triangles to D_H).
    Case cases[] = {{"bumpy sphere", solver::build_boundary_mesh(test::bumpy_sphere_scene(1.5), 0), 9.33, 4,
                     solver::Oracle::guaranteed},
                    {"faceted sphere", solver::build_boundary_mesh(test::geodesic_sphere_scene(16, 1.5, false), 0),
                     0.99, 30, solver::Oracle::heuristic}};
    Rng rng(6, 6, 6);
    for (Case& k : cases) {
        const solver::BoundaryMesh& mesh = k.mesh;
        std::vector<uint32_t> parent = test::node_parents(mesh);
        std::vector<uint32_t> leaf_of(mesh.triangles.size(), UINT32_MAX);
        for (uint32_t i = 0; i < mesh.nodes.size(); ++i)
            if (mesh.nodes[i].leaf())
                for (uint32_t t = mesh.nodes[i].first; t < mesh.nodes[i].first + mesh.nodes[i].count; ++t)
                    leaf_of[t] = i;
        SolverOptions base;
        base.oracle = k.oracle;
        const SolverOptions brute = test::no_culling(k.oracle);
        int holders = 0, ancestors = 0, multi = 0;
        const double tol = 1e-9 * mesh.scale;  // the same triangle solves in every variant: positions agree to rounding
        for (int i = 0; i < k.receivers; ++i) {
            glm::dvec3 v = in_ball(rng, 0.85 * k.radius);
            // Lights roughly on the receiver's side, so that most receivers have a root to check.
            glm::dvec3 side = glm::normalize(v + 0.7 * k.radius * on_sphere(rng));
            glm::dvec3 l = i == 0 ? k_w09_light : (1.5 + 8.5 * rng.next_double()) * k.radius * side;
            std::vector<Connection> truth = connect(mesh, v, l, brute);
            multi += truth.size() > 1;
            const solver::CullFrame f = solver::make_cull_frame(v, l, mesh.eta);
            for (const Connection& c : truth) {
                // The spindle's premise at the root itself: angle VPL ≥ π − δ_max (§6.4).
                EXPECT_LE(glm::dot(c.w_v, c.w_l), -f.kappa + 1e-12);
                const solver::SolverTriangle& t = mesh.triangles[c.triangle];
                solver::SphereView sv = solver::view_sphere(f, t.center, t.radius);
                EXPECT_FALSE(solver::cull_plane_sidedness(f, t)) << k.name;
                EXPECT_FALSE(solver::cull_half_vector_cone(f, sv, t.cone)) << k.name;
                EXPECT_FALSE(solver::cull_spindle_exact(f, t.center, t.radius)) << k.name;
                EXPECT_FALSE(solver::cull_critical_angle(f, sv, t.cone)) << k.name;
                ++holders;
                for (uint32_t n = leaf_of[c.triangle]; n != UINT32_MAX; n = parent[n], ++ancestors) {
                    const solver::PnNode& node = mesh.nodes[n];
                    solver::SphereView nv = solver::view_sphere(f, node.center, node.radius);
                    EXPECT_FALSE(solver::cull_cone_sidedness(nv, node.cone)) << k.name << " node " << n;
                    EXPECT_FALSE(solver::cull_critical_angle(f, nv, node.cone)) << k.name << " node " << n;
                    EXPECT_FALSE(solver::cull_spindle_node(f, nv, node.center, node.radius)) << k.name << " node " << n;
                    EXPECT_FALSE(solver::cull_half_vector_cone(f, nv, node.cone)) << k.name << " node " << n;
                }
            }
            EXPECT_TRUE(same_set(connect(mesh, v, l, base), truth, tol)) << k.name << ": default vs brute force";
            SolverOptions variants[5] = {base, base, base, base, base};
            variants[0].cull_sidedness = false;
            variants[1].cull_critical = false;
            variants[2].cull_spindle = false;
            variants[3].cull_hcone = false;
            variants[4].use_tree = false;
            for (int j = 0; j < 5; ++j)
                EXPECT_TRUE(same_set(connect(mesh, v, l, variants[j]), truth, tol)) << k.name << ": ablation " << j;
        }
        std::printf("%s: %d root triangles and %d ancestor nodes checked against every cull test, %d receivers with "
                    "several roots\n",
                    k.name, holders, ancestors, multi);
        EXPECT_GE(holders, k.receivers / 2);  // the check must have something to check
        // Receivers with several roots (measured 11 of 30 on the faceted sphere, none of the bumpy sphere's 4).
        if (std::string(k.name) == "faceted sphere") {
            EXPECT_GE(multi, 8) << k.name;
        }
    }
}

TEST(MeshQuery, BumpySphereRootsPerReceiver) {
    // The measured set-up of §6.6: 40 receivers uniform in the ball of radius 8.5, W09's light, η = 1.5.
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::bumpy_sphere_scene(1.5), 0);
    Rng rng(40, 0, 9);
    const int n_v = 40;
    double funnel[5] = {0, 0, 0, 0, 0}, hcone_alone = 0, side_hcone = 0, spindle_alone = 0, critical_alone = 0;
    std::vector<int> per_receiver;
    solver::SolverStats stats;
    for (int i = 0; i < n_v; ++i) {
        glm::dvec3 v = in_ball(rng, 8.5);
        const solver::CullFrame f = solver::make_cull_frame(v, k_w09_light, mesh.eta);
        for (const solver::SolverTriangle& t : mesh.triangles) {
            solver::SphereView sv = solver::view_sphere(f, t.center, t.radius);
            bool side = !solver::cull_plane_sidedness(f, t);
            // The table's spindle row is the sphere-cone form: angle(v̂, −l̂) ≤ δ_max + θ_V + θ_L.
            bool spindle =
                sv.contains || std::acos(std::clamp(glm::dot(sv.v_hat, -sv.l_hat), -1.0, 1.0)) <=
                                   f.delta_max + std::asin(sv.sin_v) + std::asin(sv.sin_l) + solver::tol::angle;
            bool critical = !solver::cull_critical_angle(f, sv, t.cone);
            bool hcone = !solver::cull_half_vector_cone(f, sv, t.cone);
            funnel[0] += 1;
            funnel[1] += side;
            funnel[2] += side && spindle;
            funnel[3] += side && spindle && critical;
            funnel[4] += side && spindle && critical && hcone;
            hcone_alone += hcone, side_hcone += side && hcone, spindle_alone += spindle, critical_alone += critical;
        }
        std::vector<Connection> cs = connect(mesh, v, k_w09_light, SolverOptions{}, &stats);
        per_receiver.push_back(int(cs.size()));
        for (const Connection& c : cs) {
            // Snell independently of the half-vector form, and S1–S5 (§2.2).
            EXPECT_LT(test::snell_mismatch(c.w_l, c.w_v, c.n_s, mesh.eta), 1e-8);
            EXPECT_GT(glm::dot(k_w09_light - c.p, c.n_s), 0);
            EXPECT_LT(glm::dot(v - c.p, c.n_s), 0);
            EXPECT_GT(glm::dot(k_w09_light - c.p, c.n_g), 0);
            EXPECT_LT(glm::dot(v - c.p, c.n_g), 0);
            EXPECT_GT(glm::dot(c.n_s, c.n_g), 0);
            EXPECT_LT(glm::length(c.w_v - glm::normalize(v - c.p)), 1e-12);
        }
    }
    std::vector<int> sorted = per_receiver;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (int r : per_receiver) mean += r;
    mean /= n_v;
    const char* rows[5] = {"all triangles", "plane sidedness", "spindle (sphere-cone form)", "critical-angle cone",
                           "H-cone (\"interval\")"};
    const double w09[5] = {9680, 4745, 1614, 1434, 25.2};
    std::printf("funnel per receiver (this mesh | method.md §6.6 on W09's mesh):\n");
    for (int s = 0; s < 5; ++s) std::printf("  %-28s %8.1f | %7.1f\n", rows[s], funnel[s] / n_v, w09[s]);
    std::printf("  %-28s %8.2f | %7.2f   (min %d, median %d, max %d)\n", "roots found", mean, 1.12, sorted.front(),
                sorted[sorted.size() / 2], sorted.back());
    std::printf("  single tests: H-cone alone %.1f (W09 124), sidedness + H-cone %.1f (25.2), spindle alone %.1f, "
                "critical alone %.1f\n",
                hcone_alone / n_v, side_hcone / n_v, spindle_alone / n_v, critical_alone / n_v);
    std::printf("  tree: %.1f node visits and %.1f leaf triangles per receiver (§7.4 measured 283 and 73)\n",
                double(stats.nodes_visited) / n_v, double(stats.triangles_tested) / n_v);
    // §6.6: at most 3 roots per receiver on the bumpy sphere, about one on average (1.12 on W09's mesh; ours is
    // an analogue with the same radius range, so ±0.4), and the H-cone is by far the most selective single test.
    EXPECT_LE(sorted.back(), 3);
    EXPECT_NEAR(mean, 1.12, 0.4);
    EXPECT_LT(hcone_alone, 0.2 * std::min(spindle_alone, critical_alone));
    EXPECT_LE(funnel[4] / n_v, 100);
    EXPECT_EQ(stats.stack_overflows, 0u);
    EXPECT_EQ(stats.root_overflows, 0u);
}

TEST(MeshQuery, GuaranteedAndHeuristicAgreeOnMeshes) {
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::bumpy_sphere_scene(1.5), 0);
    Rng rng(50, 1, 9);
    SolverOptions heuristic, guaranteed;
    guaranteed.oracle = solver::Oracle::guaranteed;
    int roots = 0, uncertified = 0, multi = 0;
    for (int i = 0; i < 50; ++i) {
        glm::dvec3 v = in_ball(rng, 8.5);
        glm::dvec3 l = k_w09_light;
        if (i % 2 == 0) {
            glm::dvec3 dir = on_sphere(rng);
            l = (20 + 100 * rng.next_double()) * dir;
        }
        std::vector<Connection> h = connect(mesh, v, l, heuristic), g = connect(mesh, v, l, guaranteed);
        // Both polish their roots to rounding; 1e-9·S is the dedupe scale of §1.6.
        EXPECT_TRUE(same_set(h, g, 1e-9 * mesh.scale)) << "receiver " << i << ": " << h.size() << " vs " << g.size();
        roots += int(g.size());
        multi += g.size() > 1;
        for (const Connection& c : g) uncertified += !c.certified;
    }
    std::printf("bumpy sphere, 50 receivers: %d connections (%d receivers with several), %d uncertified by the "
                "guaranteed oracle\n",
                roots, multi, uncertified);
    EXPECT_GT(roots, 25);
}

}  // namespace snell
