// Directional and spot lights on the CPU reference: a directional light renders as the point light far away with
// the same irradiance (flat and shading-normal boundaries, an occluder inside the medium, both volume estimators, and
// naive); a spot whose cone covers the boundary renders as its point light; a narrow spot darkens what its cone
// leaves out.
#include "core/error.h"
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/light_fixtures.h"

#include <cstdio>
#include <gtest/gtest.h>
#include <tuple>

namespace snell {

namespace {

const std::string k_assets = std::string(SNELL_SOURCE_DIR) + "/assets/";

RenderResult render(const Scene& scene, int size, uint32_t spp, uint32_t seed, VolumeEstimator estimator,
                    Method method = Method::walter) {
    RenderSettings s;
    s.width = s.height = size, s.spp = spp, s.seed = seed, s.method = method;
    s.volume_estimator = estimator;
    return cpu::CpuRenderer(scene, s).render();
}

void sun_equals_far_point(const std::string& name, int size, uint32_t spp, VolumeEstimator estimator,
                          Method method = Method::walter) {
    const Scene sun = test::with_sun(load_scene(k_assets + name + ".glb"));
    const Scene point = test::with_far_point(sun, test::k_far_radii);
    // One seed for both: neither light draws a random number, so the two renders take the same samples and their
    // means are compared paired (light_fixtures.h), resolved to 1% (issue 12 item 5; 5% with independent seeds).
    RenderResult a = render(sun, size, spp, 31, estimator, method), b = render(point, size, spp, 31, estimator, method);
    test::expect_same_light(a, b, name + " sun vs far point (" + volume_estimator_name(estimator) + ")", 0.01,
                            test::far_model_error(test::k_far_radii), true);
}

}  // namespace

// The flat slab: flat facets, the closed-form root and D∞ = η² cos θ_V/cos θ_L.
TEST(DirectionalLight, FlatSlabEqualsTheFarPointLight) {
    sun_equals_far_point("flat_slab", 24, 16, VolumeEstimator::sample);
}

// The teapot: flat facets with an occluder inside the medium (visibility V→P, surface receivers on the teapot).
TEST(DirectionalLight, TeapotEqualsTheFarPointLight) {
    sun_equals_far_point("teapot", 24, 64, VolumeEstimator::sample);
}

// The smooth sphere: shading normals, Gauss–Newton with a fixed w_L and the ray-differential D∞ (the beam's
// focusing); `integrate` follows the roots along the eye rays (root_curve.h with a light at infinity).
TEST(DirectionalLight, ShadingNormalSphereEqualsTheFarPointLight) {
    sun_equals_far_point("sphere_1280", 24, 64, VolumeEstimator::sample);
    sun_equals_far_point("sphere_1280", 24, 16, VolumeEstimator::integrate);
}

// naive: the straight shadow ray to infinity, no 1/d².
TEST(DirectionalLight, NaiveEqualsTheFarPointLight) {
    sun_equals_far_point("teapot", 24, 64, VolumeEstimator::sample, Method::naive);
}

TEST(DirectionalLight, PathtraceSaysItCannotReachALightAtInfinity) {
    const Scene sun = test::with_sun(load_scene(k_assets + "teapot_sphere_light.glb"));
    RenderSettings s;
    s.method = Method::pathtrace;
    try {
        cpu::CpuRenderer r(sun, s);
        ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("directional light"), std::string::npos) << m;
        EXPECT_NE(m.find("walter or naive"), std::string::npos) << m;
    }
}

TEST(SpotLight, ConeCoveringTheBoundaryEqualsThePointLight) {
    // Inside the inner cone the falloff is exactly 1: the same image as the point light, bit for bit, seed for seed.
    const Scene point = load_scene(k_assets + "teapot.glb");
    const Scene spot = test::with_spot(point, 1.5, 2.0);
    RenderResult a = render(spot, 16, 4, 5, VolumeEstimator::sample),
                 b = render(point, 16, 4, 5, VolumeEstimator::sample);
    EXPECT_GT(test::image_mean(b.mean), 0.0);
    EXPECT_EQ(a.mean.rgb, b.mean.rgb);
}

TEST(SpotLight, NarrowConeDarkensWhatItLeavesOut) {
    const Scene point = load_scene(k_assets + "teapot.glb");
    // A cone of half the boundary's angular size: the medium outside it goes dark, so the image holds clearly less
    // light than under the point light, but some (the cone's centre is lit as before).
    const Scene narrow = test::with_spot(point, 0.25, 0.5);
    RenderResult p = render(point, 16, 8, 7, VolumeEstimator::sample),
                 n = render(narrow, 16, 8, 8, VolumeEstimator::sample);
    const double mp = test::image_mean(p.mean), mn = test::image_mean(n.mean);
    std::printf("teapot: point %.5g, narrow spot %.5g (ratio %.3f)\n", mp, mn, mn / mp);
    EXPECT_GT(mn, 0.02 * mp);
    EXPECT_LT(mn, 0.8 * mp);
    // Pixel by pixel the spot never adds light (its falloff is at most 1): no pixel brighter than under the point light
    // by more than 5 standard errors.
    size_t brighter = 0;
    for (size_t i = 0; i < p.mean.rgb.size(); ++i)
        brighter += n.mean.rgb[i] - p.mean.rgb[i] >
                    5 * std::sqrt(double(n.variance.rgb[i]) + double(p.variance.rgb[i])) + 1e-12;
    EXPECT_EQ(brighter, 0u);
    // Aimed away, the cone leaves everything out: black, on every path (walter, naive, outside surfaces).
    const Scene away = test::with_spot(point, 0.25, 0.5, true);
    for (Method m : {Method::walter, Method::naive})
        EXPECT_EQ(test::image_mean(render(away, 16, 2, 9, VolumeEstimator::sample, m).mean), 0.0) << method_name(m);
}

TEST(SpotLight, ConeCullLeavesTheImageUnchangedAndCulls) {
    // The spot-cone cull (solver::cull_spot_cone) leaves out only roots whose falloff is exactly 0, so the image is the
    // same bit for bit with and without it; for the narrow spot it culls (fewer nodes visited and triangles tested),
    // for the cone covering the boundary it culls nothing. sphere_1280: small triangles, so a narrow cone leaves whole
    // subtrees out (the teapot's 12-triangle box has none). Narrow: 0.25 of the angle with_spot's bounding sphere
    // subtends (its radius is the box's half-diagonal, √3 times the sphere's), 0.107 rad from 4.2 away, so the cone
    // lights a disc of about half the sphere's radius. At 0.5 the cone (0.215 rad) left out only a ring 0.027 rad wide
    // inside the sphere's 0.243: triangles (0.021 rad) fit in it, leaves of four (0.031 rad and more) never did, so no
    // node could be culled.
    const Scene point = load_scene(k_assets + "sphere_1280.glb");
    for (const auto& [inner, outer, culls] : {std::tuple{0.1, 0.25, true}, std::tuple{1.5, 2.0, false}}) {
        const Scene spot = test::with_spot(point, inner, outer);
        RenderSettings s;
        s.width = s.height = 16, s.spp = 4, s.seed = 11, s.volume_estimator = VolumeEstimator::sample;
        RenderResult on = cpu::CpuRenderer(spot, s).render();
        s.solver.cull_spot = false;
        RenderResult off = cpu::CpuRenderer(spot, s).render();
        const solver::SolverStats& a = on.stats.solver;
        const solver::SolverStats& b = off.stats.solver;
        std::printf(
            "sphere_1280 spot outer %.2f: nodes %llu -> %llu, triangles tested %llu -> %llu, spot culled %llu\n", outer,
            (unsigned long long)b.nodes_visited, (unsigned long long)a.nodes_visited,
            (unsigned long long)b.triangles_tested, (unsigned long long)a.triangles_tested,
            (unsigned long long)a.spot_culled);
        EXPECT_GT(test::image_mean(on.mean), 0.0);
        EXPECT_EQ(on.mean.rgb, off.mean.rgb) << "outer " << outer;
        EXPECT_EQ(b.spot_culled, 0u);
        if (culls) {
            EXPECT_GT(a.spot_culled, 0u);
            EXPECT_LT(a.nodes_visited, b.nodes_visited);
            EXPECT_LT(a.triangles_tested, b.triangles_tested);
        } else {
            EXPECT_EQ(a.spot_culled, 0u);
            EXPECT_EQ(a.nodes_visited, b.nodes_visited);
            EXPECT_EQ(a.triangles_tested, b.triangles_tested);
        }
    }
}

}  // namespace snell
