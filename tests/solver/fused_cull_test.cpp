// The traversal's fused culling tests (solver/fused_cull.h) decide as their cull.h references, node by node and
// triangle by triangle, on random spheres, cones, triangles, receivers, lights and indices, and with each ablation
// switch off: never culling what a reference keeps, and keeping what one culls only where the fused H-cone's bounded
// ball radius (a hair larger) makes it; the two-lane node test gives each lane the scalar verdict bit for bit.
#include "core/math.h"
#include "core/rng.h"
#include "scene/gltf_loader.h"
#include "solver/cull.h"
#include "solver/fused_cull.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace snell {

namespace {

double uniform(Rng& rng, double a, double b) { return a + (b - a) * rng.next_double(); }

glm::dvec3 unit(Rng& rng) {
    double z = uniform(rng, -1, 1), ph = uniform(rng, 0, 2 * k_pi), r = std::sqrt(1 - z * z);
    return {r * std::cos(ph), r * std::sin(ph), z};
}

/// The reference decision of connect.cpp before the fused tests: any enabled test of cull.h culls.
bool reference_node(const solver::CullFrame& f, const solver::SolverOptions& o, const glm::dvec3& c, double r,
                    const solver::NormalCone& cone) {
    const solver::SphereView s = solver::view_sphere(f, c, r);
    return (o.cull_sidedness && solver::cull_cone_sidedness(s, cone)) ||
           (o.cull_critical && solver::cull_critical_angle(f, s, cone)) ||
           (o.cull_spindle && solver::cull_spindle_node(f, s, c, r)) ||
           (o.cull_hcone && solver::cull_half_vector_cone(f, s, cone));
}

bool reference_triangle(const solver::CullFrame& f, const solver::SolverOptions& o, const solver::SolverTriangle& t) {
    const solver::SphereView s = solver::view_sphere(f, t.center, t.radius);
    return (o.cull_sidedness && solver::cull_plane_sidedness(f, t)) ||
           (o.cull_hcone && solver::cull_half_vector_cone(f, s, t.cone)) ||
           (o.cull_spindle && solver::cull_spindle_exact(f, t.center, t.radius)) ||
           (o.cull_critical && solver::cull_critical_angle(f, s, t.cone));
}

}  // namespace

TEST(FusedCull, NodesAndTrianglesDecideAsTheReference) {
    Rng rng(8128, 1, 2);
    const double etas[] = {1.5, 0.75, 2.42, 1.0001, 1.33, 1.0 / 2.42};
    int nodes = 0, node_culled = 0, node_mismatch = 0, tris = 0, tri_culled = 0, tri_mismatch = 0, lane_mismatch = 0;
    int node_bolder = 0, tri_bolder = 0;
    solver::PnNode previous;  // the other lane: the previous draw's node, tested under this draw's frame
    previous.radius = 1;
    solver::PnNode ring[4];
    solver::SolverTriangle tring[4];
    for (int i = 0; i < 200000; ++i) {
        const double eta = etas[i % 6];
        const glm::dvec3 c(uniform(rng, -10, 10), uniform(rng, -10, 10), uniform(rng, -10, 10));
        const double r = std::exp(uniform(rng, std::log(1e-4), std::log(8.0)));
        const glm::dvec3 v = c + std::exp(uniform(rng, std::log(1e-3), std::log(20.0))) * unit(rng);
        const glm::dvec3 l = c + std::exp(uniform(rng, std::log(0.1), std::log(200.0))) * unit(rng);
        solver::NormalCone cone;
        const double phi = i % 7 == 0 ? k_pi : i % 7 == 1 ? 0.0 : std::exp(uniform(rng, std::log(1e-5), std::log(2.5)));
        cone.set(unit(rng), phi);
        solver::SolverOptions o;  // every fourth draw turns one test off
        if (i % 4 == 3) {
            const int k = (i / 4) % 4;
            o.cull_sidedness = k != 0, o.cull_critical = k != 1, o.cull_spindle = k != 2, o.cull_hcone = k != 3;
        }
        const solver::CullFrame f = solver::make_cull_frame(v, l, eta);
        const solver::FusedCull k = solver::make_fused_cull(f, o);
        const bool ref = reference_node(f, o, c, r, cone);
        solver::PnNode node;  // no slab (plane_spread < 0): the cull.h tests alone
        node.center = c, node.radius = r, node.cone = cone;
        const solver::Culled verdict = solver::cull_node_fused(k, node);
        const bool fused = verdict != solver::Culled::none;
        // The two-lane test must give each lane the scalar verdict, whatever the other lane holds.
        solver::Culled pair[2];
        solver::cull_node_fused2(k, node, previous, pair);
        lane_mismatch += pair[0] != verdict || pair[1] != solver::cull_node_fused(k, previous);
        // Four lanes (AVX2 where the CPU has it): this node and the last three, each against its scalar verdict.
        ring[i % 4] = node;
        if (i >= 3) {
            const solver::PnNode* four[4] = {&ring[0], &ring[1], &ring[2], &ring[3]};
            solver::Culled quad[4];
            solver::cull_node_fused4(k, four, quad);
            for (int j = 0; j < 4; ++j) lane_mismatch += quad[j] != solver::cull_node_fused(k, ring[j]);
        }
        previous = node;
        ++nodes, node_culled += ref, node_mismatch += ref != fused, node_bolder += fused && !ref;
        if (ref != fused && node_mismatch <= 5)
            std::printf("  node mismatch: reference %d fused %d eta %g r %g phi %g\n", ref, fused, eta, r, phi);
        // A triangle about the same centre: random corners within r, normals tilted by up to ~60°.
        glm::dvec3 p[3], n[3];
        for (int j = 0; j < 3; ++j) p[j] = c + r * uniform(rng, 0.2, 1.0) * unit(rng);
        const glm::dvec3 ng = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
        const double tilt = uniform(rng, 0.0, 1.0);
        for (glm::dvec3& nj : n) nj = glm::normalize(ng + tilt * unit(rng));
        const solver::SolverTriangle t = i % 5 == 0 ? test::make_triangle(p[0], p[1], p[2])
                                                    : test::make_triangle(p[0], p[1], p[2], &n[0], &n[1], &n[2]);
        const bool tref = reference_triangle(f, o, t);
        const solver::Culled tverdict = solver::cull_triangle_fused(k, t);
        const bool tfused = tverdict != solver::Culled::none;
        tring[i % 4] = t;
        if (i >= 3) {
            const solver::SolverTriangle* four[4] = {&tring[0], &tring[1], &tring[2], &tring[3]};
            solver::Culled quad[4];
            solver::cull_triangle_fused4(k, four, quad);
            for (int j = 0; j < 4; ++j) lane_mismatch += quad[j] != solver::cull_triangle_fused(k, tring[j]);
        }
        ++tris, tri_culled += tref, tri_mismatch += tref != tfused, tri_bolder += tfused && !tref;
        if (tref != tfused && tri_mismatch <= 5)
            std::printf("  triangle mismatch: reference %d fused %d eta %g\n", tref, tfused, eta);
    }
    std::printf(
        "nodes: %d, culled %d, differing %d (culled only by the fused test: %d; two- and four-lane tests against "
        "the scalar ones: %d, AVX2 %s); triangles: %d, culled %d, differing %d (%d)\n",
        nodes, node_culled, node_mismatch, node_bolder, lane_mismatch,
        solver::fused_cull_has_avx2() ? "used" : "absent", tris, tri_culled, tri_mismatch, tri_bolder);
    EXPECT_EQ(lane_mismatch, 0);  // the same operations in the same order: bit-identical verdicts
    // Culling what the reference keeps could lose a root: only a rounding coincidence at a threshold could do it,
    // which random draws do not hit. Keeping what it culls costs time only: rare (measured 0.02%).
    EXPECT_EQ(node_bolder, 0);
    EXPECT_EQ(tri_bolder, 0);
    EXPECT_LE(node_mismatch, nodes / 500);
    EXPECT_LE(tri_mismatch, tris / 500);
    EXPECT_GT(node_culled, nodes / 10);  // both outcomes well represented
    EXPECT_LT(node_culled, nodes - nodes / 10);
    EXPECT_GT(tri_culled, tris / 10);
}

TEST(FusedCull, SlabCullsOnlyNodesWhoseTrianglesAllFailPlaneSidedness) {
    // The Pool's boundary (planar walls and floor beside the wavy top) and the bumpy sphere: every node the slab test
    // culls holds no triangle that passes the exact plane sidedness test of §6.2.
    Rng rng(8128, 3, 4);
    for (const char* name : {"pool", "bumpy_sphere"}) {
        const Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + name + ".glb");
        const solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
        std::vector<uint32_t> lo(mesh.nodes.size()), hi(mesh.nodes.size());
        for (size_t i = mesh.nodes.size(); i-- > 0;) {
            const solver::PnNode& n = mesh.nodes[i];
            lo[i] = n.leaf() ? n.first : lo[n.left];
            hi[i] = n.leaf() ? n.first + n.count : hi[n.right];
        }
        int culled = 0, violations = 0;
        for (int q = 0; q < 200; ++q) {
            const glm::dvec3 v = mesh.bound_center + mesh.bound_radius * 0.9 * uniform(rng, 0, 1) * unit(rng);
            const glm::dvec3 l = mesh.bound_center + mesh.bound_radius * uniform(rng, 1.2, 5) * unit(rng);
            const solver::CullFrame f = solver::make_cull_frame(v, l, mesh.eta);
            const solver::FusedCull k = solver::make_fused_cull(f, {});
            for (uint32_t i = 0; i < mesh.nodes.size(); ++i) {
                const solver::PnNode& n = mesh.nodes[i];
                if (!solver::fused_slab_culls(k, n, solver::fused_view(k, n.center, n.radius))) continue;
                ++culled;
                for (uint32_t t = lo[i]; t < hi[i]; ++t)
                    violations += !solver::cull_plane_sidedness(f, mesh.triangles[t]);
            }
        }
        std::printf("%s: %d nodes culled by the slab over 200 queries, %d violations\n", name, culled, violations);
        EXPECT_EQ(violations, 0) << name;
        EXPECT_GT(culled, 200) << name;
    }
}

}  // namespace snell
