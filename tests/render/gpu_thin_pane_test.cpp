// Thin panes on the Vulkan renderer: a pane in front of a lit medium passes t·(1 − F) at each pixel's angle, one
// between the medium and the sun darkens it by t·(1 − F) at the sun's angle (walter and naive), and the window scene
// (both panes, a lit diffuse base) and the mirror scene (the reflected branch, split) agree with the CPU reference.
// Negative controls as on the CPU (tests/render/thin_pane_test.cpp). Small images: lavapipe is slow.
#include "cpu/cpu_renderer.h"
#include "tests/support/gpu_renderer_gate.h"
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

RenderSettings settings(uint32_t spp, uint32_t seed, Method method = Method::walter, uint32_t split_depth = 0) {
    RenderSettings s;
    s.width = s.height = 16, s.spp = spp, s.seed = seed, s.method = method;
    s.split_depth = split_depth;
    return s;
}

}  // namespace

TEST(GpuThinPane, InFrontOfTheMediumPassesTOneMinusFresnel) {
    const Scene with = test::front_scene(true), without = test::front_scene(false);
    RenderResult a, b;
    std::string why;
    bool ok = test::checked_gpu_render(with, settings(96, 1), a, why);
    REQUIRE_GPU(ok ? &a : nullptr, why);
    ASSERT_TRUE(test::checked_gpu_render(without, settings(96, 2), b, why)) << why;
    RenderResult expected = test::scaled_per_pixel(b, without, {0, 0, 1}, through_pane);
    test::expect_same_light(a, expected, "pane in front (vulkan)", 0.05);
    EXPECT_GT(z_against(a, b, k_pane_transmission), k_control_z);                                  // F ignored
    EXPECT_GT(z_against(a, b, 1.0), k_control_z);                                                  // a transparent pane
    EXPECT_GT(z_against(a, test::scaled_per_pixel(b, without, {0, 0, 1}, swapped)), k_control_z);  // t·F
    EXPECT_GT(test::image_mean(a.mean), 0.5 * test::image_mean(expected.mean));  // an opaque (black) pane
}

TEST(GpuThinPane, BetweenTheMediumAndTheSunDarkensByTOneMinusFresnel) {
    const Scene with = test::shadow_scene(true), without = test::shadow_scene(false);
    const double k = through_pane(std::cos(test::k_sun_tilt));
    for (Method method : {Method::walter, Method::naive}) {
        SCOPED_TRACE(method_name(method));
        RenderResult a, b;
        std::string why;
        bool ok = test::checked_gpu_render(with, settings(32, 3, method), a, why);
        REQUIRE_GPU(ok ? &a : nullptr, why);
        ASSERT_TRUE(test::checked_gpu_render(without, settings(32, 3, method), b, why)) << why;
        RenderResult expected = test::scaled_per_pixel(b, without, {0, 1, 0}, [k](double) { return k; });
        // One seed, the same samples: paired, resolved to 1% with the CPU test's 1e-4 allowance (thin_pane_test.cpp).
        test::expect_same_light(a, expected, std::string("pane towards the sun (vulkan, ") + method_name(method) + ")",
                                0.01, 1e-4, true);
        EXPECT_GT(z_against(a, b, k_pane_transmission), k_control_z);                  // F ignored
        EXPECT_GT(z_against(a, b, 1.0), k_control_z);                                  // a transparent pane
        EXPECT_GT(z_against(a, b, swapped(std::cos(test::k_sun_tilt))), k_control_z);  // t·F
        EXPECT_GT(test::image_mean(a.mean), 0.5 * test::image_mean(expected.mean));    // an opaque pane
    }
}

TEST(GpuThinPane, WindowAndMirrorAgreeWithTheCpu) {
    // The window: the sun through one pane, a point light through the other, whose diffuse base it lights; the
    // mirror: the reflected branch (split at the first event, so it waits on the pending stack). The CPU renders the
    // same samples (seed and count): the twins draw the same random numbers, so the means are compared paired, to 1%.
    struct Case {
        const char* name;
        Scene scene;
        uint32_t split;
        double resolve;
    };
    // The mirror resolves 5%: its paired σ is 0.46% at 32 spp, as for independent renders, so the twins do not take
    // the same samples there (the split's pending branch draws its numbers in another order; measured, not traced).
    const Case cases[] = {{"window", test::window_scene(), 1, 0.01}, {"mirror", test::mirror_scene(false), 1, 0.05}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        RenderResult g;
        std::string why;
        bool ok = test::checked_gpu_render(c.scene, settings(32, 5, Method::walter, c.split), g, why);
        REQUIRE_GPU(ok ? &g : nullptr, why);
        RenderResult r = cpu::CpuRenderer(c.scene, settings(32, 5, Method::walter, c.split)).render();
        test::expect_same_light(g, r, std::string(c.name) + ": vulkan vs cpu", c.resolve, 0.0, true);
        // A 10% difference, twice the 5% the test resolves, would be seen at its own rejection level of 4.
        EXPECT_GT(z_against(g, r, 1.1), 4.0);
    }
}

}  // namespace snell
