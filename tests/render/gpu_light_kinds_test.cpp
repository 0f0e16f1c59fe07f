// Directional and spot lights on the Vulkan renderer: a directional light renders as the far point light with the same
// irradiance and as the CPU reference does (flat and shading-normal boundaries, both volume estimators on the flat
// ones); a spot whose cone covers the boundary renders as its point light, and one aimed away renders black. Small
// images: lavapipe is slow.
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/gpu_renderer_gate.h"
#include "tests/support/light_fixtures.h"

#include <cstdio>
#include <gtest/gtest.h>
#include <tuple>

namespace snell {

namespace {

const std::string k_assets = std::string(SNELL_SOURCE_DIR) + "/assets/";

RenderSettings settings(int size, uint32_t spp, uint32_t seed, VolumeEstimator estimator = VolumeEstimator::sample) {
    RenderSettings s;
    s.width = s.height = size, s.spp = spp, s.seed = seed;
    s.volume_estimator = estimator;
    return s;
}

/// The sun against the far point light on Vulkan (`far_too`, image means resolved to `resolve`: the f32 far light's
/// model error, far_model_error(1000) = 1% of the mean, bounds what that comparison can see) and against the CPU
/// reference at the same seed and sample count: the twins draw the same random numbers, so that mean test is paired
/// (light_fixtures.h) and resolved to 1% (issue 12 item 5).
void sun_on_gpu(const std::string& name, int size, uint32_t spp, VolumeEstimator estimator, bool far_too,
                double resolve) {
    const Scene sun = test::with_sun(load_scene(k_assets + name + ".glb"));
    const Scene point = test::with_far_point(sun, test::k_far_radii_f32);
    const std::string tag = name + " (" + volume_estimator_name(estimator) + ")";
    RenderResult a, b;
    std::string why;
    bool ok = test::checked_gpu_render(sun, settings(size, spp, 41, estimator), a, why);
    REQUIRE_GPU(ok ? &a : nullptr, why);
    if (far_too) {
        ASSERT_TRUE(test::checked_gpu_render(point, settings(size, spp, 41, estimator), b, why)) << why;
        test::expect_same_light(a, b, tag + " sun vs far point (vulkan)", resolve,
                                test::far_model_error(test::k_far_radii_f32), true);
    }
    RenderResult c = cpu::CpuRenderer(sun, settings(size, spp, 41, estimator)).render();
    test::expect_same_light(a, c, tag + " sun, vulkan vs cpu", 0.01, 0.0, true);
}

}  // namespace

// Flat facets: the closed-form root and D∞; `integrate` follows the roots of a light at infinity along the eye rays.
TEST(GpuDirectionalLight, FlatSlabEqualsTheFarPointLightAndTheCpu) {
    sun_on_gpu("flat_slab", 16, 16, VolumeEstimator::sample, true, 0.05);
    sun_on_gpu("flat_slab", 16, 16, VolumeEstimator::integrate, false, 0.05);
}

// Shading normals: Gauss–Newton with a fixed w_L and the ray-differential D∞ in f32. The smooth sphere focuses the
// beam into folds inside the medium, where `sample`'s point values are heavy-tailed; the paired mean tests do not
// mind (the same samples on both sides: paired σ 0.02% against the CPU at 192 spp, where the independent test had to
// resolve 10%), so 48 spp suffice.
TEST(GpuDirectionalLight, ShadingNormalSphereEqualsTheFarPointLightAndTheCpu) {
    sun_on_gpu("sphere_1280", 16, 48, VolumeEstimator::sample, true, 0.05);
}

TEST(GpuSpotLight, ConeCoveringTheBoundaryEqualsThePointLightAndAwayIsBlack) {
    const Scene point = load_scene(k_assets + "teapot.glb");
    RenderResult p, s, away;
    std::string why;
    bool ok = test::checked_gpu_render(point, settings(16, 2, 5), p, why);
    REQUIRE_GPU(ok ? &p : nullptr, why);
    // Inside the inner cone the falloff is exactly 1: the same image, seed for seed.
    ASSERT_TRUE(test::checked_gpu_render(test::with_spot(point, 1.5, 2.0), settings(16, 2, 5), s, why)) << why;
    EXPECT_GT(test::image_mean(p.mean), 0.0);
    EXPECT_EQ(s.mean.rgb, p.mean.rgb);
    ASSERT_TRUE(test::checked_gpu_render(test::with_spot(point, 0.25, 0.5, true), settings(16, 2, 6), away, why))
        << why;
    EXPECT_EQ(test::image_mean(away.mean), 0.0);
}

TEST(GpuSpotLight, ConeCullLeavesTheImageUnchangedAndCulls) {
    // lib/solver/cull.glsl's cull_spot_cone leaves out only roots whose f32 falloff is exactly 0: the same image bit
    // for bit with and without it (SolverOptions::cull_spot, GpuFrame::scales.y); the narrow spot culls (fewer nodes
    // and triangles tested on the device), the covering one culls nothing. sphere_1280: small triangles, so a narrow
    // cone leaves whole subtrees out (the teapot's 12-triangle box has none). Narrow: 0.25 of the angle with_spot's
    // bounding sphere subtends (its radius is the box's half-diagonal, √3 times the sphere's), 0.107 rad from 4.2 away,
    // so the cone lights a disc of about half the sphere's radius. At 0.5 the cone (0.215 rad) left out only a ring
    // 0.027 rad wide inside the sphere's 0.243: triangles (0.021 rad) fit in it, leaves of four (0.031 rad and more)
    // never did, so no node could be culled.
    const Scene point = load_scene(k_assets + "sphere_1280.glb");
    for (const auto& [inner, outer, culls] : {std::tuple{0.1, 0.25, true}, std::tuple{1.5, 2.0, false}}) {
        const Scene spot = test::with_spot(point, inner, outer);
        RenderSettings s = settings(16, 2, 12);
        RenderResult on, off;
        std::string why;
        bool ok = test::checked_gpu_render(spot, s, on, why);
        REQUIRE_GPU(ok ? &on : nullptr, why);
        s.solver.cull_spot = false;
        ASSERT_TRUE(test::checked_gpu_render(spot, s, off, why)) << why;
        const solver::SolverStats& a = on.stats.solver;
        const solver::SolverStats& b = off.stats.solver;
        std::printf("sphere_1280 spot outer %.2f on Vulkan: nodes %llu -> %llu, triangles tested %llu -> %llu\n", outer,
                    (unsigned long long)b.nodes_visited, (unsigned long long)a.nodes_visited,
                    (unsigned long long)b.triangles_tested, (unsigned long long)a.triangles_tested);
        EXPECT_GT(test::image_mean(on.mean), 0.0);
        EXPECT_EQ(on.mean.rgb, off.mean.rgb) << "outer " << outer;
        if (culls) {
            EXPECT_LT(a.nodes_visited, b.nodes_visited);
            EXPECT_LT(a.triangles_tested, b.triangles_tested);
        } else {
            EXPECT_EQ(a.nodes_visited, b.nodes_visited);
            EXPECT_EQ(a.triangles_tested, b.triangles_tested);
        }
    }
}

}  // namespace snell
