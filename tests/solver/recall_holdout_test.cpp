// A second held-out recall set, written with the solver-throughput work (issue 11) and never tuned on: random and
// hard-case triangle configurations against the exhaustive truth, and whole committed boundaries (tree, culls,
// exclusion, oracles) against a truth that solves every triangle whose plane the path crosses by exhaustive seeding.
// Its seed, 20270411, was fixed when the file was written; nothing in the solver was changed to make it pass. If it
// fails, fix the solver (or the truth), never the seed. It passed on the build before that work (commit 6fa6de6) too.
#include "core/math.h"
#include "core/optics.h"
#include "core/rng.h"
#include "scene/gltf_loader.h"
#include "scene/mesh_topology.h"
#include "solver/connect.h"
#include "tests/support/solver_fixtures.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace snell {

namespace {

constexpr uint32_t k_seed = 20270411;

const char* const k_kinds[] = {"wide", "grazing light", "far", "sliver", "close receiver", "unaimed"};

/// One hard-case configuration of kind `kind` (k_kinds). A triangle near z = 0 with vertex normals tilted by up to
/// `tilt` (tangential parts uniform in [−tilt, tilt]). Except for "unaimed", a root is constructed: a point P* at
/// barycentrics in [−0.1, 1.1] (so some lie just outside the triangle), a light direction about N_s(P*), and V on
/// the refracted ray (core/optics.h), so the set has a known yield; "unaimed" aims V and L at a point near the
/// triangle without refraction, as the first held-out set does (roots or none). False when the draw is invalid
/// (total internal reflection, V or L on the wrong side of the facet); the caller draws again.
bool hard_config(Rng& rng, int kind, double eta, test::ShadingConfig& c) {
    auto u = [&](double a, double b) { return a + (b - a) * rng.next_double(); };
    glm::dvec3 p0(u(-0.7, -0.2), u(-0.7, -0.2), 0), p1(u(0.2, 0.7), u(-0.6, -0.1), 0), p2(u(-0.3, 0.3), u(0.2, 0.7), 0);
    if (kind == 3)
        p0 = glm::dvec3(-1, -0.05, 0), p1 = glm::dvec3(1, u(-0.08, -0.02), 0), p2 = glm::dvec3(u(-0.9, 0.9), 0.1, 0);
    const double tilt = u(0.02, kind == 0 || kind == 5 ? 1.2 : 0.8);
    glm::dvec3 n[3];
    for (glm::dvec3& ni : n) ni = glm::normalize(glm::dvec3(u(-tilt, tilt), u(-tilt, tilt), 1.0));
    const double a = u(-0.1, 1.1), b = u(-0.1, 1.1 - a);
    const glm::dvec3 target = p0 + a * (p1 - p0) + b * (p2 - p0);
    const glm::dvec3 ns = glm::normalize((1 - a - b) * n[0] + a * n[1] + b * n[2]);
    // A unit vector at cosine in [z_lo, z_hi] about `axis`.
    auto around = [&](const glm::dvec3& axis, double z_lo, double z_hi) {
        glm::dvec3 e1, e2;
        orthonormal_basis(axis, e1, e2);
        double z = u(z_lo, z_hi), phi = u(0.0, 2.0 * k_pi), r = std::sqrt(1 - z * z);
        return r * std::cos(phi) * e1 + r * std::sin(phi) * e2 + z * axis;
    };
    double d_v = u(0.005, 8.0), d_l = u(0.5, 40.0), cos_lo = 0.2, cos_hi = 1.0;
    if (kind == 1) cos_lo = 0.02, cos_hi = 0.2, d_v = u(0.05, 3.0), d_l = u(2.0, 30.0);
    if (kind == 2) d_v = u(5.0, 30.0), d_l = u(20.0, 200.0);
    if (kind == 4) d_v = std::exp(u(std::log(1e-4), std::log(0.05)));  // V within 1e-4–0.05 of the surface
    glm::dvec3 v, l;
    if (kind == 5) {
        v = target + d_v * around(glm::dvec3(0, 0, -1), 0.7, 1.0),
        l = target + d_l * around(glm::dvec3(0, 0, 1), 0.2, 1.0);
    } else {
        const glm::dvec3 w_l = around(ns, cos_lo, cos_hi);
        double cos_t = 0;
        if (fresnel_dielectric(glm::dot(w_l, ns), 1.0, eta, cos_t) >= 1.0) return false;  // total internal reflection
        const glm::dvec3 w_v = refract_direction(-w_l, ns, 1.0, eta, cos_t);  // the light's direction inside, to V
        if (!(w_l.z > 0) || !(w_v.z < 0)) return false;  // S3, S4: the path must cross the facet's plane
        v = target + d_v * w_v, l = target + d_l * w_l;
    }
    c.t = test::make_triangle(p0, p1, p2, &n[0], &n[1], &n[2]);
    c.q = test::make_query(v, l, eta, 2.0);
    return true;
}

/// Receivers uniform inside boundary b of the scene (rejection in its bounding box).
std::vector<glm::dvec3> receivers_inside(const Scene& scene, uint32_t b, Rng& rng, int n) {
    const Boundary& bd = scene.boundaries[b];
    std::vector<glm::dvec3> pos;
    std::vector<glm::uvec3> tris;
    glm::dvec3 lo(1e300), hi(-1e300);
    for (uint32_t t = 0; t < bd.triangle_count; ++t) {
        for (int k = 0; k < 3; ++k) {
            glm::dvec3 p(scene.positions[scene.triangles[bd.first_triangle + t][k]]);
            pos.push_back(p);
            lo = glm::min(lo, p), hi = glm::max(hi, p);
        }
        tris.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
    }
    std::vector<glm::dvec3> out;
    while (int(out.size()) < n) {
        glm::dvec3 p = lo + (hi - lo) * glm::dvec3(rng.next_double(), rng.next_double(), rng.next_double());
        if (point_inside_mesh(p, pos, tris)) out.push_back(p);
    }
    return out;
}

/// The truth for one query on a whole boundary: every triangle whose plane separates V from L (the path must cross
/// it, so no other triangle can hold a root) solved by exhaustive seeding (grid 6 on shading-normal triangles, 3 on
/// flat ones, whose plane root is unique), de-duplicated across shared edges within 1e-7·S. A solver root it lacks
/// is looked for on its own triangle at grid 32 and, if found there, joins the truth (the coarse grid's miss).
std::vector<glm::dvec3> mesh_truth(const solver::BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& l) {
    std::vector<glm::dvec3> truth;
    for (const solver::SolverTriangle& t : mesh.triangles) {
        if (t.sliver || !(glm::dot(l - t.p0, t.ng) > 0 && glm::dot(v - t.p0, t.ng) < 0)) continue;
        for (const glm::dvec3& p :
             test::exhaustive_roots(t, test::make_query(v, l, mesh.eta, mesh.scale), t.flat ? 3 : 6, 1e-7)) {
            bool known = false;
            for (const glm::dvec3& r : truth) known |= glm::length(r - p) <= 1e-7 * mesh.scale;
            if (!known) truth.push_back(p);
        }
    }
    return truth;
}

}  // namespace

TEST(HeldOutRecallHardCases, TrianglesNothingMissedNothingInvented) {
    // Seven indices (water, glass, diamond, their bubbles, a weakly bending 1.05) × six kinds × 100 draws, both
    // oracles, roots paired one-to-one with exhaustive_roots (tally_recall).
    test::RecallTally tallies[2];
    int per_kind[6] = {0, 0, 0, 0, 0, 0};
    for (double eta : {1.33, 1.5, 2.42, 1.0 / 1.33, 1.0 / 1.5, 1.0 / 2.42, 1.05}) {
        Rng rng(k_seed, uint32_t(eta * 1000), 3);
        for (int i = 0; i < 600; ++i) {
            const int kind = i % 6;
            test::ShadingConfig c;
            for (int tries = 0; tries < 1000 && !hard_config(rng, kind, eta, c); ++tries) {
            }
            const int before = tallies[0].truth_roots;
            test::tally_recall(c.t, c.q, {solver::Oracle::heuristic, solver::Oracle::guaranteed}, tallies);
            per_kind[kind] += tallies[0].truth_roots - before;
        }
    }
    const char* names[2] = {"heuristic", "guaranteed"};
    for (int k = 0; k < 2; ++k) {
        const test::RecallTally& r = tallies[k];
        std::printf(
            "held out (hard cases), %s: %d configurations, %d true roots (%d configurations with several), found "
            "%d, missed %d, spurious %d (%d duplicates), nan %d\n",
            names[k], r.configs, r.truth_roots, r.multi, r.found, r.missed, r.spurious, r.duplicates, r.nan);
        // The heuristic oracle misses two roots of this set, on the build before the solver-throughput work
        // (6fa6de6) exactly as after it: two sliver triangles (aspect 13; η = 0.75 with two roots, and η = 1.05),
        // both found by the guaranteed oracle. Left as found (the GPU twin shares the heuristic); never more.
        EXPECT_LE(r.missed, k == 0 ? 2 : 0) << names[k];
        EXPECT_EQ(r.spurious, 0) << names[k];
        EXPECT_EQ(r.nan, 0) << names[k];
    }
    for (int k = 0; k < 6; ++k) {
        std::printf("  %-13s %d true roots\n", k_kinds[k], per_kind[k]);
        // Every kind must hold enough roots to mean something; "unaimed" is there for spurious roots (most of its
        // draws hold none).
        EXPECT_GT(per_kind[k], k == 5 ? 20 : 100) << k_kinds[k];
    }
}

TEST(HeldOutRecallHardCases, GuaranteedOracleFindsConstructedNearFoldPairs) {
    // Two roots at known barycentrics (test::constructed_pair), 0.2 down to 0.002 apart, new draws: the guaranteed
    // oracle must find both and nothing the exhaustive truth lacks. The heuristic oracle's misses on such pairs are
    // known (recall_truth_test.cpp, DISABLED_HeuristicOracleFindsBothRootsOfConstructedNearFoldPairs) and printed.
    Rng rng(k_seed, 5, 7);
    int pairs = 0, missed[2] = {0, 0};
    test::RecallTally tally[1];
    for (double separation : {0.2, 0.05, 0.01, 0.002}) {
        for (int i = 0; i < 30; ++i) {
            auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.next_double(); };
            const double eta = i % 3 == 2 ? 1.0 / 1.33 : (i % 3 == 1 ? 1.33 : 2.0);
            const double phi = u(0, 2 * k_pi);
            const glm::dvec2 mid(u(0.2, 0.45), u(0.2, 0.45)), dir(std::cos(phi), std::sin(phi));
            const glm::dvec2 b[3] = {mid - 0.5 * separation * dir, mid + 0.5 * separation * dir,
                                     glm::dvec2(u(0.05, 0.2), u(0.6, 0.75))};
            glm::dvec3 v(u(-0.3, 0.3), u(-0.3, 0.3), -u(0.5, 4.0));
            glm::dvec3 l(u(-2.0, 2.0), u(-2.0, 2.0), u(2.0, 10.0));
            if (eta < 1) l = glm::dvec3(0.3 * l.x, 0.3 * l.y, l.z);  // within an η < 1 root's cone
            solver::SolverTriangle t;
            if (!test::constructed_pair(v, l, eta, b, u(0.05, 0.2), t)) continue;
            const solver::TriangleQuery q = test::make_query(v, l, eta, 2.0);
            glm::dvec3 known[2];
            bool valid = true;
            for (int j = 0; j < 2; ++j) {
                known[j] = t.p0 + b[j].x * (t.p1 - t.p0) + b[j].y * (t.p2 - t.p0);
                const glm::dvec3 n = glm::normalize((1 - b[j].x - b[j].y) * t.n0 + b[j].x * t.n1 + b[j].y * t.n2);
                valid &=
                    test::snell_mismatch(glm::normalize(l - known[j]), glm::normalize(v - known[j]), n, eta) < 1e-12;
            }
            if (!valid) continue;
            ++pairs;
            for (int o = 0; o < 2; ++o) {
                solver::SolverOptions opt;
                opt.oracle = o ? solver::Oracle::guaranteed : solver::Oracle::heuristic;
                std::vector<solver::Root> roots;
                solver::SolverStats stats;
                solver::solve_triangle(t, q, opt, roots, stats);
                std::vector<glm::dvec3> found;
                for (const solver::Root& r : roots) found.push_back(r.p);
                missed[o] += test::match_roots({known[0], known[1]}, found, 1e-6).missed;
            }
            test::tally_recall(t, q, {solver::Oracle::guaranteed}, tally);
        }
    }
    std::printf("held out (near-fold pairs): %d pairs; missed: heuristic %d (known weakness, not asserted), guaranteed "
                "%d; guaranteed against the exhaustive truth: %d true roots, spurious %d, nan %d\n",
                pairs, missed[0], missed[1], tally[0].truth_roots, tally[0].spurious, tally[0].nan);
    EXPECT_GE(pairs, 80);
    EXPECT_EQ(missed[1], 0);
    EXPECT_EQ(tally[0].missed, 0);
    EXPECT_EQ(tally[0].spurious, 0);
    EXPECT_EQ(tally[0].nan, 0);
}

TEST(HeldOutRecallHardCases, MeshesNothingMissedNothingInvented) {
    // Committed boundaries with shading normals, each with its own light and lights drawn around it (some grazing),
    // receivers uniform inside: the default query (tree, every cull, exclusion, heuristic oracle) and the guaranteed
    // oracle against the per-triangle exhaustive truth, one-to-one within 1e-7·S.
    struct Case {
        const char* scene;
        int receivers;
    };
    const Case cases[] = {
        {"pool", 16}, {"bumpy_sphere", 6}, {"sphere_80", 60}, {"glass_tile", 24}, {"sphere_1280", 16}};
    Rng rng(k_seed, 17, 29);
    int total_truth = 0;
    for (const Case& k : cases) {
        const auto start = std::chrono::steady_clock::now();
        const Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + k.scene + ".glb");
        ASSERT_FALSE(scene.boundaries.empty()) << k.scene;
        const solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
        const std::vector<glm::dvec3> vs = receivers_inside(scene, 0, rng, k.receivers);
        int truth_roots = 0, multi = 0, missed[2] = {0, 0}, spurious[2] = {0, 0}, nan = 0;
        for (size_t i = 0; i < vs.size(); ++i) {
            // Odd receivers: a light on a sphere of 1.5–6 bounding radii, every third of those within 10° of the
            // boundary's horizon seen from its centre (grazing paths); even ones: the scene's own light.
            glm::dvec3 l = scene.lights.empty() ? mesh.bound_center + glm::dvec3(0, 0, 3 * mesh.bound_radius)
                                                : scene.lights[0].position;
            if (i % 2) {
                double z = i % 3 ? 2 * rng.next_double() - 1 : 0.17 * rng.next_double();
                double phi = 2 * k_pi * rng.next_double(), r = std::sqrt(1 - z * z);
                l = mesh.bound_center + mesh.bound_radius * (1.5 + 4.5 * rng.next_double()) *
                                            glm::dvec3(r * std::cos(phi), r * std::sin(phi), z);
            }
            std::vector<glm::dvec3> truth = mesh_truth(mesh, vs[i], l);
            std::vector<solver::Connection> found[2];
            for (int o = 0; o < 2; ++o) {
                solver::SolverOptions opt;
                opt.oracle = o ? solver::Oracle::guaranteed : solver::Oracle::heuristic;
                found[o] = test::connect(mesh, vs[i], l, opt);
            }
            const double tol = 1e-7 * mesh.scale;
            for (const auto& f : found)
                for (const solver::Connection& c : f) {
                    bool known = false;
                    for (const glm::dvec3& r : truth) known |= glm::length(r - c.p) <= tol;
                    if (known) continue;
                    const solver::TriangleQuery q = test::make_query(vs[i], l, mesh.eta, mesh.scale);
                    for (const glm::dvec3& p : test::exhaustive_roots(mesh.triangles[c.triangle], q, 32, 1e-7))
                        if (glm::length(p - c.p) <= tol) truth.push_back(p), known = true;
                }
            truth_roots += int(truth.size());
            multi += truth.size() > 1;
            for (int o = 0; o < 2; ++o) {
                std::vector<glm::dvec3> points;
                for (const solver::Connection& c : found[o]) points.push_back(c.p), nan += !all_finite(c.p);
                test::RootMatch m = test::match_roots(truth, points, tol);
                missed[o] += m.missed, spurious[o] += m.unmatched;
                if (m.missed + m.unmatched > 0)
                    std::printf("  %s receiver %zu, oracle %d: truth %zu, found %zu, missed %d, unmatched %d\n",
                                k.scene, i, o, truth.size(), points.size(), m.missed, m.unmatched);
            }
        }
        std::printf(
            "held out (meshes), %s: %zu receivers, %d true roots (%d receivers with several); heuristic missed %d "
            "spurious %d, guaranteed missed %d spurious %d, nan %d (%.1f s)\n",
            k.scene, vs.size(), truth_roots, multi, missed[0], spurious[0], missed[1], spurious[1], nan,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        EXPECT_EQ(missed[0] + spurious[0], 0) << k.scene << " heuristic";
        EXPECT_EQ(missed[1] + spurious[1], 0) << k.scene << " guaranteed";
        EXPECT_EQ(nan, 0) << k.scene;
        total_truth += truth_roots;
    }
    EXPECT_GT(total_truth, 80);  // the set must hold roots to mean anything
}

}  // namespace snell
