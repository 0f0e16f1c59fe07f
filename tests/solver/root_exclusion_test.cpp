// The Taylor-model exclusion (solver/root_exclusion.h) is sound: a (sub)triangle it declares root-free holds no root
// of the exhaustive truth, on random configurations from mild to extreme, down to sub-triangles at depth 3; and it
// is useful: it excludes most of the triangles that hold no root.
#include "core/math.h"
#include "core/rng.h"
#include "solver/root_exclusion.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

bool inside(const solver::SubTriangle& s, const glm::dvec2& uv, double margin) {
    const glm::dvec2 e1 = s.b - s.a, e2 = s.c - s.a, d = uv - s.a;
    const double det = e1.x * e2.y - e1.y * e2.x;
    const double bs = (d.x * e2.y - d.y * e2.x) / det, bt = (e1.x * d.y - e1.y * d.x) / det;
    return bs >= -margin && bt >= -margin && bs + bt <= 1 + margin;
}

}  // namespace

TEST(RootExclusion, NeverExcludesASubTriangleHoldingARoot) {
    Rng rng(4711, 2, 9);
    int configs = 0, with_roots = 0, tested = 0, excluded = 0, rootless = 0, rootless_excluded = 0, violations = 0;
    for (double eta : {1.33, 1.5, 2.42, 1.0 / 1.33, 1.0 / 2.42, 1.02}) {
        for (int i = 0; i < 400; ++i) {
            // Tilts from nearly flat to ~50°, receivers from 1e-3 to 5 below the surface.
            const double s_hi = i % 4 == 0 ? 0.05 : (i % 4 == 1 ? 0.3 : 1.2);
            const double d_lo = i % 3 == 0 ? 0.001 : 0.05, d_hi = i % 3 == 0 ? 0.05 : 5.0;
            test::ShadingConfig c = test::random_shading_config(rng, eta, 0.01, s_hi, d_lo, d_hi);
            ++configs;
            // The truth: roots inside the triangle (exhaustive seeding, grid 12).
            std::vector<glm::dvec2> roots;
            for (const glm::dvec3& p : test::exhaustive_roots(c.t, c.q, 12, 1e-9))
                roots.push_back(solver::barycentrics(c.t, p));
            with_roots += !roots.empty();
            // The triangle, its 4 children and 16 grandchildren and 64 great-grandchildren.
            std::vector<solver::SubTriangle> level = {solver::SubTriangle{}};
            for (int depth = 0; depth <= 3; ++depth) {
                std::vector<solver::SubTriangle> next;
                for (const solver::SubTriangle& s : level) {
                    ++tested;
                    bool holds = false;
                    for (const glm::dvec2& uv : roots) holds |= inside(s, uv, 1e-9);
                    const bool ex = solver::excludes_roots(c.t, c.q, s);
                    excluded += ex;
                    rootless += !holds;
                    rootless_excluded += !holds && ex;
                    if (ex && holds) {
                        ++violations;
                        std::printf("  excluded a root: eta %g depth %d V (%g %g %g) L (%g %g %g)\n", eta, depth,
                                    c.q.v.x, c.q.v.y, c.q.v.z, c.q.l.x, c.q.l.y, c.q.l.z);
                    }
                    solver::SubTriangle children[4];
                    solver::split4(s, children);
                    next.insert(next.end(), children, children + 4);
                }
                level = next;
            }
        }
    }
    std::printf("%d configurations (%d with roots), %d sub-triangles tested, %d excluded; %d of the %d root-free ones "
                "excluded (%.0f%%), %d violations\n",
                configs, with_roots, tested, excluded, rootless_excluded, rootless,
                100.0 * rootless_excluded / rootless, violations);
    EXPECT_EQ(violations, 0);
    EXPECT_GT(with_roots, configs / 10);         // the set holds roots to protect
    EXPECT_GT(rootless_excluded, rootless / 2);  // and the test is worth its cost
}

}  // namespace snell
