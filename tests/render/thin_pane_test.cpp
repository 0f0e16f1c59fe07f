// Thin panes (thin-walled KHR_materials_transmission) on the CPU reference: a pane between the camera and a lit medium
// passes t·(1 − F) of it at each pixel's angle, one between the medium and the light darkens it by t·(1 − F) at the
// light's angle (walter, naive and pathtrace alike), the mirror branch carries F of the mirrored world, and the
// diffuse base carries (1 − t)(1 − F) of an opaque surface's light. Each comparison has negative controls: the same
// test against F ignored, against a fully transparent pane and against an opaque one must fail.
#include "cpu/cpu_renderer.h"
#include "tests/support/image_stats.h"
#include "tests/support/light_fixtures.h"
#include "tests/support/pane_scenes.h"

#include <cstdio>
#include <gtest/gtest.h>

namespace snell {

namespace {

using test::k_control_z;
using test::k_pane_transmission;
using test::swapped;
using test::through_pane;
using test::z_against;

RenderResult render(const Scene& scene, uint32_t spp, uint32_t seed, Method method = Method::walter,
                    uint32_t split_depth = 0) {
    RenderSettings s;
    s.width = s.height = 16, s.spp = spp, s.seed = seed, s.method = method;
    s.split_depth = split_depth;
    return cpu::CpuRenderer(scene, s).render();
}

}  // namespace

TEST(ThinPane, InFrontOfTheMediumPassesTOneMinusFresnel) {
    const Scene with = test::front_scene(true), without = test::front_scene(false);
    for (Method method : {Method::walter, Method::naive}) {
        SCOPED_TRACE(method_name(method));
        // 1024 spp: the pane's Fresnel choice draws random numbers, so the two renders' samples differ (paired
        // σ 0.7% at 64 spp, as for independent ones) and the 1% resolve (issue 12 item 5) needs σ ≤ 0.25%.
        RenderResult a = render(with, 1024, 1, method), b = render(without, 1024, 1, method);
        RenderResult expected = test::scaled_per_pixel(b, without, {0, 0, 1}, through_pane);
        // resolve 0.01: the mean test must see a 1% error, far below the 18% of F at normal incidence that the
        // controls below differ by at the least.
        test::expect_same_light(a, expected, std::string("pane in front (") + method_name(method) + ")", 0.01, 0.0,
                                true);
        // Negative controls: F ignored (t alone), a transparent pane (1), t·F instead of t·(1 − F), and an opaque
        // pane (the old loader's reading; albedo 0: a black image, less than half the expected mean).
        EXPECT_GT(z_against(a, b, k_pane_transmission), k_control_z);
        EXPECT_GT(z_against(a, b, 1.0), k_control_z);
        EXPECT_GT(z_against(a, test::scaled_per_pixel(b, without, {0, 0, 1}, swapped)), k_control_z);
        EXPECT_GT(test::image_mean(a.mean), 0.5 * test::image_mean(expected.mean));
    }
}

TEST(ThinPane, BetweenTheMediumAndTheSunDarkensByTOneMinusFresnel) {
    // Every connection to the sun crosses the horizontal pane at the sun's tilt: the whole image scales by one factor.
    const Scene with = test::shadow_scene(true), without = test::shadow_scene(false);
    const double k = k_pane_transmission * (1.0 - test::pane_fresnel(std::cos(test::k_sun_tilt)));
    for (Method method : {Method::walter, Method::naive}) {
        SCOPED_TRACE(method_name(method));
        RenderResult a = render(with, 32, 3, method), b = render(without, 32, 3, method);
        RenderResult expected = test::scaled_per_pixel(b, without, {0, 1, 0}, [k](double) { return k; });
        std::printf("pane towards the sun (%s): factor %.4f, measured %.4f\n", method_name(method), k,
                    test::image_mean(a.mean) / test::image_mean(b.mean));
        // Paired (one seed, the same samples): resolved to 1%, with 1e-4 of the mean allowed for a systematic
        // difference the paired test sees and the independent one could not (walter −4e-5 at 10 paired σ, measured;
        // its cause — the pane's ε offsets or the per-pixel model — not traced, 100× below the resolve).
        test::expect_same_light(a, expected, std::string("pane towards the sun (") + method_name(method) + ")", 0.01,
                                1e-4, true);
        EXPECT_GT(z_against(a, b, k_pane_transmission), k_control_z);                  // F ignored
        EXPECT_GT(z_against(a, b, 1.0), k_control_z);                                  // a transparent pane
        EXPECT_GT(z_against(a, b, swapped(std::cos(test::k_sun_tilt))), k_control_z);  // t·F instead of t·(1 − F)
        EXPECT_GT(test::image_mean(a.mean), 0.5 * test::image_mean(expected.mean));    // an opaque pane: a black box
    }
}

TEST(ThinPane, PathtraceAgreesWithWalterThroughAPaneTowardsASphereLight) {
    // pathtrace reaches the sphere light by hitting it through the pane (t·(1 − F) at each ray's own angle); walter
    // connects to sampled light points through it. Both must agree, and differ from the render without the pane.
    const Scene with = test::shadow_scene(true, true), without = test::shadow_scene(false, true);
    RenderResult w = render(with, 64, 5), p = render(with, 4096, 6, Method::pathtrace);
    test::expect_same_light(p, w, "pane towards a sphere light, pathtrace vs walter", 0.1);
    RenderResult none = render(without, 64, 7);
    EXPECT_GT(z_against(p, none, 1.0), k_control_z);  // the pane ignored by pathtrace's ray to the light
    const double ratio = test::image_mean(p.mean) / test::image_mean(none.mean);
    std::printf("pathtrace through the pane / walter without: %.4f\n", ratio);
    // The rays cross the pane within ±12° of 40°, where t·(1 − F) lies in [0.59, 0.61]; 0.1 covers the noise.
    EXPECT_NEAR(ratio, k_pane_transmission * (1.0 - test::pane_fresnel(std::cos(test::k_sun_tilt))), 0.1);
}

TEST(ThinPane, MirrorBranchCarriesFresnelOfTheMirroredWorld) {
    const Scene pane = test::mirror_scene(false), mirrored = test::mirror_scene(true);
    RenderResult b = render(mirrored, 64, 8);
    RenderResult expected =
        test::scaled_per_pixel(b, mirrored, {0, 0, 1}, [](double c) { return test::pane_fresnel(c); });
    for (uint32_t split : {0u, 1u}) {
        SCOPED_TRACE("split depth " + std::to_string(split));
        RenderResult a = render(pane, split ? 64 : 1024, 9, Method::walter, split);
        test::expect_same_light(a, expected, "pane as a mirror, split " + std::to_string(split), 0.05);
        EXPECT_GT(z_against(a, b, 1.0), k_control_z);  // a perfect mirror
        // 10% more than F at normal incidence (F grows by < 1% over the view): twice the 5% the test resolves, so 4
        // (its own rejection level) suffices here.
        EXPECT_GT(z_against(a, b, test::pane_fresnel(1.0) * 1.1), 4.0);
        // 1 − F mirrored instead of F (the swapped split).
        EXPECT_GT(z_against(a, test::scaled_per_pixel(b, mirrored, {0, 0, 1},
                                                      [](double c) { return 1.0 - test::pane_fresnel(c); })),
                  k_control_z);
    }
}

TEST(ThinPane, DiffuseBaseCarriesTheRestOfAnOpaqueSurfacesLight) {
    const Scene pane = test::diffuse_scene(true), opaque = test::diffuse_scene(false);
    RenderResult a = render(pane, 16, 10), b = render(opaque, 16, 10);
    const double t = 0.4;
    RenderResult expected = test::scaled_per_pixel(b, opaque, {0, 0, 1},
                                                   [t](double c) { return (1.0 - t) * (1.0 - test::pane_fresnel(c)); });
    test::expect_same_light(a, expected, "pane's diffuse base", 0.01, 0.0, true);
    EXPECT_GT(z_against(a, b, 1.0 - t), k_control_z);  // F ignored
    EXPECT_GT(z_against(a, b, 1.0), k_control_z);      // the old opaque surface
}

}  // namespace snell
