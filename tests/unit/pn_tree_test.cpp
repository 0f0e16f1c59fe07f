// Invariants of the position–normal tree (method.md §7): leaves partition the triangles, node boxes, spheres and
// normal cones contain everything below them, the depth-first layout, and the cone union of §7.3.
#include "core/math.h"
#include "core/rng.h"
#include "solver/boundary_mesh.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace snell {

namespace {

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

/// `outer` contains `inner` when every direction within inner.angle of inner.axis lies within outer.angle of
/// outer.axis. 1e-12 rad absorbs the rounding of the atan2 angles; a cone of angle π contains everything.
bool cone_contains(const solver::NormalCone& outer, const solver::NormalCone& inner) {
    if (outer.angle >= k_pi) return true;
    return angle_between(outer.axis, inner.axis) + inner.angle <= outer.angle + 1e-12;
}

bool cone_contains(const solver::NormalCone& outer, const glm::dvec3& n) {
    return outer.angle >= k_pi || angle_between(outer.axis, glm::normalize(n)) <= outer.angle + 1e-12;
}

/// Random triangles in a box with vertex normals tilted up to ~70° from their facet normal: shading triangles with
/// wide cones, some flipped to "any direction", and no spatial coherence for the split to exploit.
Scene random_soup(uint32_t n, uint32_t seed) {
    Rng rng(seed, 0, 3);
    auto u = [&] { return 2 * rng.next_double() - 1; };
    // Coordinates drawn z, y, x: GCC's order of a constructor's arguments, written out because C++ leaves it
    // unspecified and clang (the sanitizer builds) goes x, y, z, which gave them other soups from the same seed.
    auto u3 = [&] {
        double z = u(), y = u(), x = u();
        return glm::dvec3(x, y, z);
    };
    std::vector<glm::vec3> pos, nrm;
    std::vector<glm::uvec3> tris;
    for (uint32_t i = 0; i < n; ++i) {
        glm::dvec3 c = 5.0 * u3();
        glm::dvec3 p[3] = {c + 0.3 * u3(), c + 0.3 * u3(), c + 0.3 * u3()};
        glm::dvec3 ng = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
        for (int k = 0; k < 3; ++k) {
            pos.emplace_back(p[k]);
            glm::dvec3 tilt = u3();  // drawn before the scale, as GCC evaluated the product
            double scale = 1.5 * rng.next_double();
            nrm.emplace_back(glm::normalize(ng + scale * tilt));
        }
        tris.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    return test::boundary_scene(pos, nrm, tris, 1.5);
}

struct NamedMesh {
    std::string name;
    Scene scene;
    solver::BoundaryMesh mesh;
};

std::vector<NamedMesh> meshes() {
    std::vector<NamedMesh> out;
    out.push_back({"bumpy sphere", test::bumpy_sphere_scene(1.5), {}});
    out.push_back({"faceted geodesic sphere", test::geodesic_sphere_scene(8, 1.5, false), {}});
    out.push_back({"random soup", random_soup(3001, 7), {}});
    out.push_back({"five triangles", random_soup(5, 8), {}});
    for (NamedMesh& m : out) m.mesh = solver::build_boundary_mesh(m.scene, 0);
    return out;
}

/// The contiguous triangle range under each node (depth-first storage makes every subtree's leaves adjacent).
std::vector<std::pair<uint32_t, uint32_t>> node_ranges(const solver::BoundaryMesh& mesh) {
    std::vector<std::pair<uint32_t, uint32_t>> range(mesh.nodes.size());
    for (size_t i = mesh.nodes.size(); i-- > 0;) {
        const solver::PnNode& n = mesh.nodes[i];
        range[i] = n.leaf() ? std::make_pair(n.first, n.first + n.count)
                            : std::make_pair(range[n.left].first, range[n.right].second);
        if (!n.leaf()) {
            EXPECT_EQ(range[n.left].second, range[n.right].first) << "node " << i << " is not contiguous";
        }
    }
    return range;
}

}  // namespace

TEST(PnTree, EveryTriangleInExactlyOneLeaf) {
    for (const NamedMesh& m : meshes()) {
        const solver::BoundaryMesh& mesh = m.mesh;
        ASSERT_EQ(mesh.triangles.size(), m.scene.triangles.size()) << m.name;
        std::vector<int> leaf_count(mesh.triangles.size(), 0), scene_count(m.scene.triangles.size(), 0);
        for (const solver::PnNode& n : mesh.nodes) {
            if (!n.leaf()) continue;
            EXPECT_LE(n.count, 4u) << m.name;
            for (uint32_t t = n.first; t < n.first + n.count; ++t) {
                ASSERT_LT(t, mesh.triangles.size()) << m.name;
                ++leaf_count[t];
            }
        }
        // Every stored triangle in exactly one leaf, and the stored triangles a permutation of the scene's.
        for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
            EXPECT_EQ(leaf_count[t], 1) << m.name << " triangle " << t;
            ++scene_count[mesh.triangles[t].scene_triangle];
        }
        for (uint32_t t = 0; t < scene_count.size(); ++t)
            EXPECT_EQ(scene_count[t], 1) << m.name << " scene triangle " << t;
    }
}

TEST(PnTree, NodeBoxesAndSpheresContainTheirTriangles) {
    for (const NamedMesh& m : meshes()) {
        const solver::BoundaryMesh& mesh = m.mesh;
        auto range = node_ranges(mesh);
        for (uint32_t i = 0; i < mesh.nodes.size(); ++i) {
            const solver::PnNode& n = mesh.nodes[i];
            // The centre: the box centre, or a point found closer to the smallest enclosing ball's (inside the box),
            // whichever gives the smaller sphere (boundary_mesh.cpp).
            const glm::dvec3 box_center = 0.5 * (n.lo + n.hi);
            EXPECT_TRUE(glm::all(glm::greaterThanEqual(n.center, n.lo)) && glm::all(glm::lessThanEqual(n.center, n.hi)))
                << m.name << " node " << i;
            double box_radius = 0;
            for (uint32_t t = range[i].first; t < range[i].second; ++t)
                for (const glm::dvec3& p : {mesh.triangles[t].p0, mesh.triangles[t].p1, mesh.triangles[t].p2})
                    box_radius = std::max(box_radius, glm::length(p - box_center));
            EXPECT_LE(n.radius, box_radius + 1e-12 * mesh.scale) << m.name << " node " << i;
            for (uint32_t t = range[i].first; t < range[i].second; ++t) {
                const solver::SolverTriangle& tr = mesh.triangles[t];
                for (const glm::dvec3& p : {tr.p0, tr.p1, tr.p2}) {
                    // The box is a min/max of these very doubles: containment is exact.
                    EXPECT_TRUE(p.x >= n.lo.x && p.y >= n.lo.y && p.z >= n.lo.z && p.x <= n.hi.x && p.y <= n.hi.y &&
                                p.z <= n.hi.z)
                        << m.name << " node " << i;
                    // The radius is the largest of these distances, recomputed identically: 1e-12·S for rounding.
                    EXPECT_LE(glm::length(p - n.center), n.radius + 1e-12 * mesh.scale) << m.name << " node " << i;
                    EXPECT_LE(glm::length(p - tr.center), tr.radius + 1e-12 * mesh.scale) << m.name;
                }
            }
        }
    }
}

TEST(PnTree, NormalConesContainChildrenAndTriangleNormals) {
    for (const NamedMesh& m : meshes()) {
        const solver::BoundaryMesh& mesh = m.mesh;
        int full_sphere = 0;
        for (uint32_t i = 0; i < mesh.nodes.size(); ++i) {
            const solver::PnNode& n = mesh.nodes[i];
            if (n.leaf()) {
                for (uint32_t t = n.first; t < n.first + n.count; ++t)
                    EXPECT_TRUE(cone_contains(n.cone, mesh.triangles[t].cone)) << m.name << " leaf " << i;
            } else {
                EXPECT_TRUE(cone_contains(n.cone, mesh.nodes[n.left].cone)) << m.name << " node " << i;
                EXPECT_TRUE(cone_contains(n.cone, mesh.nodes[n.right].cone)) << m.name << " node " << i;
            }
        }
        for (const solver::SolverTriangle& t : mesh.triangles) {
            full_sphere += t.cone.angle >= k_pi;
            EXPECT_LE(t.cone.angle, k_pi);
            for (const glm::dvec3& n : {t.n0, t.n1, t.n2, t.ng}) EXPECT_TRUE(cone_contains(t.cone, n)) << m.name;
            // §6.1: the cone holds every N_s the triangle can produce, so sample the normalised interpolation.
            for (int a = 0; a <= 8; ++a)
                for (int b = 0; a + b <= 8; ++b) {
                    glm::dvec3 nt = (1 - (a + b) / 8.0) * t.n0 + (a / 8.0) * t.n1 + (b / 8.0) * t.n2;
                    if (glm::length(nt) > 1e-9) {
                        EXPECT_TRUE(cone_contains(t.cone, nt)) << m.name;
                    }
                }
        }
        // The soup must exercise the "any direction" cone, and a smooth mesh must not need it near the leaves.
        if (m.name == "random soup") {
            EXPECT_GT(full_sphere, 0);
        }
        if (m.name == "bumpy sphere") {
            EXPECT_LT(mesh.nodes[1].cone.angle, k_pi);
        }
    }
}

TEST(PnTree, DepthFirstLayoutAndReasonableDepth) {
    for (const NamedMesh& m : meshes()) {
        const solver::BoundaryMesh& mesh = m.mesh;
        std::vector<int> parents(mesh.nodes.size(), 0);
        std::vector<uint32_t> depth(mesh.nodes.size(), 0);
        uint32_t deepest = 0;
        for (uint32_t i = 0; i < mesh.nodes.size(); ++i) {
            const solver::PnNode& n = mesh.nodes[i];
            if (n.leaf()) continue;
            EXPECT_EQ(n.left, i + 1) << m.name;  // the left child directly follows its parent
            EXPECT_GT(n.right, n.left) << m.name;
            ASSERT_LT(n.right, mesh.nodes.size()) << m.name;
            ++parents[n.left], ++parents[n.right];
            depth[n.left] = depth[n.right] = depth[i] + 1;  // parents precede children, so depth[i] is final
            deepest = std::max(deepest, depth[i] + 1);
        }
        EXPECT_EQ(parents[0], 0) << m.name;
        for (uint32_t i = 1; i < mesh.nodes.size(); ++i) EXPECT_EQ(parents[i], 1) << m.name << " node " << i;
        EXPECT_EQ(deepest, mesh.max_depth) << m.name;
        // A median split halves the count per level: depth ≈ log2(n/4); 2·log2(n) + 2 is the brief's loose cap.
        const double n = double(mesh.triangles.size());
        EXPECT_LE(double(mesh.max_depth), 2 * std::log2(n) + 2) << m.name;
        EXPECT_LE(double(mesh.max_depth), std::ceil(std::log2(n / 4)) + 1) << m.name << " (median split)";
        // The 64-entry traversal stack of §7.5 holds at most depth + 1 entries.
        EXPECT_LT(mesh.max_depth, 63u) << m.name;
    }
}

TEST(PnTree, ConeUnionContainsBothInputs) {
    Rng rng(73, 0, 1);
    auto random_axis = [&] {
        double z = 2 * rng.next_double() - 1, phi = 2 * k_pi * rng.next_double(), r = std::sqrt(1 - z * z);
        return glm::dvec3(r * std::cos(phi), r * std::sin(phi), z);
    };
    int widened = 0;
    for (int i = 0; i < 100000; ++i) {
        solver::NormalCone a, b;
        a.axis = random_axis();
        // Mix of narrow, wide, zero and full cones, and second axes near, far from and opposite to the first.
        const double angles[] = {0.0, 1e-9, 0.01, 0.3, 1.0, 1.5, 2.5, k_pi};
        a.angle = i % 3 == 0 ? angles[i % 8] : k_pi * rng.next_double() * 0.6;
        b.angle = i % 5 == 0 ? angles[(i / 5) % 8] : k_pi * rng.next_double() * 0.6;
        switch (i % 4) {
        case 0: b.axis = random_axis(); break;
        case 1: b.axis = glm::normalize(a.axis + 1e-7 * random_axis()); break;
        case 2: b.axis = glm::normalize(-a.axis + 1e-7 * random_axis()); break;
        default: b.axis = glm::normalize(a.axis + 0.2 * random_axis()); break;
        }
        solver::NormalCone c = solver::cone_union(a, b);
        ASSERT_TRUE(all_finite(c.axis) && std::isfinite(c.angle));
        EXPECT_NEAR(glm::length(c.axis), 1.0, 1e-12);
        EXPECT_TRUE(cone_contains(c, a)) << "case " << i;
        EXPECT_TRUE(cone_contains(c, b)) << "case " << i;
        EXPECT_LE(c.angle, k_pi);
        // Not wider than needed: §7.3's (θ + φ1 + φ2)/2, or the larger input when it already holds the other.
        // The new axis is rotated towards unit(b − (a·b)a), whose direction carries a rounding error of
        // ~1e-16/sin θ rad that the implementation's containment guard adds to the angle: allow 1e-14/sin θ.
        double theta = angle_between(a.axis, b.axis);
        double bound = std::max({a.angle, b.angle, 0.5 * (theta + a.angle + b.angle)});
        if (bound < k_pi - 1e-6 && theta > 1e-6) {
            EXPECT_LE(c.angle, bound + 1e-12 + 1e-14 / std::sin(theta))
                << "case " << i << " excess " << c.angle - bound;
        }
        widened += c.angle > std::max(a.angle, b.angle);
    }
    EXPECT_GT(widened, 10000);
}

}  // namespace snell
