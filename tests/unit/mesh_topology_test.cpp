// Closedness, orientation, welding and containment on hand-built meshes.
#include "scene/mesh_topology.h"

#include <gtest/gtest.h>

namespace snell {

namespace {

void box(std::vector<glm::dvec3>& p, std::vector<glm::uvec3>& t, double lo = -1, double hi = 1) {
    p.clear(), t.clear();
    for (int i = 0; i < 8; ++i) p.push_back({i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo});
    const uint32_t f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : f) t.push_back({q[0], q[1], q[2]}), t.push_back({q[0], q[2], q[3]});
}

}  // namespace

TEST(MeshTopology, ClosedOutwardBox) {
    std::vector<glm::dvec3> p;
    std::vector<glm::uvec3> t;
    box(p, t);
    ShellReport r = check_shell(p, t, 1e-9);
    EXPECT_TRUE(r.closed());
    EXPECT_TRUE(r.consistently_oriented());
    EXPECT_NEAR(r.signed_volume, 8.0, 1e-12);
    EXPECT_EQ(r.components, 1u);
}

TEST(MeshTopology, InsideOutBoxHasNegativeVolume) {
    std::vector<glm::dvec3> p;
    std::vector<glm::uvec3> t;
    box(p, t);
    for (auto& tri : t) std::swap(tri.y, tri.z);
    ShellReport r = check_shell(p, t, 1e-9);
    EXPECT_TRUE(r.closed());
    EXPECT_NEAR(r.signed_volume, -8.0, 1e-12);
}

TEST(MeshTopology, OpenAndMisorientedAreDetected) {
    std::vector<glm::dvec3> p;
    std::vector<glm::uvec3> t;
    box(p, t);
    auto open = t;
    open.pop_back();
    EXPECT_EQ(check_shell(p, open, 1e-9).open_edges, 3u);
    auto flipped = t;
    std::swap(flipped[0].y, flipped[0].z);
    EXPECT_GT(check_shell(p, flipped, 1e-9).misoriented_edges, 0u);
}

TEST(MeshTopology, WeldingJoinsSplitVerticesWithinTolerance) {
    // An unwelded box: every triangle has its own three vertices, off by up to 1e-9.
    std::vector<glm::dvec3> p, q;
    std::vector<glm::uvec3> t, u;
    box(p, t);
    for (size_t i = 0; i < t.size(); ++i) {
        for (int k = 0; k < 3; ++k) q.push_back(p[t[i][k]] + glm::dvec3(1e-9 * double(i % 3)));
        u.push_back({uint32_t(3 * i), uint32_t(3 * i + 1), uint32_t(3 * i + 2)});
    }
    EXPECT_FALSE(check_shell(q, u, 0.0).closed());
    EXPECT_TRUE(check_shell(q, u, 1e-6).closed());
}

TEST(MeshTopology, TwoDisjointBoxesAreTwoComponents) {
    std::vector<glm::dvec3> p, p2;
    std::vector<glm::uvec3> t, t2;
    box(p, t, -1, 0);
    box(p2, t2, 1, 2);
    for (auto& tri : t2) t.push_back(tri + glm::uvec3(uint32_t(p.size())));
    p.insert(p.end(), p2.begin(), p2.end());
    ShellReport r = check_shell(p, t, 1e-9);
    EXPECT_TRUE(r.closed());
    EXPECT_EQ(r.components, 2u);
    EXPECT_TRUE(point_inside_mesh({-0.5, -0.5, -0.5}, p, t));
    EXPECT_TRUE(point_inside_mesh({1.5, 1.5, 1.5}, p, t));
    EXPECT_FALSE(point_inside_mesh({0.5, 0.5, 0.5}, p, t));
}

TEST(MeshTopology, PointInsideAndDistance) {
    std::vector<glm::dvec3> p;
    std::vector<glm::uvec3> t;
    box(p, t);
    EXPECT_TRUE(point_inside_mesh({0, 0, 0}, p, t));
    EXPECT_TRUE(point_inside_mesh({0.999, -0.999, 0.5}, p, t));
    EXPECT_FALSE(point_inside_mesh({1.001, 0, 0}, p, t));
    EXPECT_FALSE(point_inside_mesh({0, 0, 5}, p, t));
    EXPECT_NEAR(point_triangle_distance({0, 0, 3}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}), 2.0, 1e-12);
    EXPECT_NEAR(point_triangle_distance({3, 0, 1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}), 2.0, 1e-12);
}

}  // namespace snell
