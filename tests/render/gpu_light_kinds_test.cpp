// Directional and spot lights on the Vulkan renderer: a directional light renders as the far point light with the same
// irradiance and as the CPU reference does (flat and shading-normal boundaries); a spot whose cone covers the boundary
// renders as its point light, and one aimed away renders black. Small images: lavapipe is slow.
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/gpu_renderer_gate.h"
#include "tests/support/light_fixtures.h"

#include <cstdio>
#include <gtest/gtest.h>

namespace snell {

namespace {

const std::string k_assets = std::string(SNELL_SOURCE_DIR) + "/assets/";

/// As in light_kinds_test.cpp: ±0.2% irradiance and 1e-3 rad over the boundary, far below what the test resolves.
/// In f32 the light sits 1000 radii away: its position's rounding turns directions by ~1e-7 rad, negligible.
constexpr double k_far = 1000.0;

RenderSettings settings(int size, uint32_t spp, uint32_t seed, Method method = Method::walter) {
    RenderSettings s;
    s.width = s.height = size, s.spp = spp, s.seed = seed, s.method = method;
    return s;
}

/// A Vulkan render with the checks every GPU render test makes: no loop-budget stop, no truncation, no validation
/// message. Null (and the test skipped or failed by REQUIRE_GPU) without Vulkan.
bool gpu_render(const Scene& scene, const RenderSettings& s, RenderResult& out, std::string& why) {
    auto gpu = test::make_gpu(scene, s, why);
    if (!gpu) return false;
    out = gpu->render();
    gpu::GpuCounters counters = gpu->read_counters();
    EXPECT_EQ(counters.budget_hits, 0u) << "invocations reached the loop budget";
    EXPECT_EQ(counters.truncated, 0u) << "the driver truncated invocations";
    EXPECT_EQ(gpu->context().validation_message_count(), 0u) << "validation-layer messages";
    return true;
}

void sun_on_gpu(const std::string& name, int size, uint32_t spp) {
    const Scene sun = test::with_sun(load_scene(k_assets + name + ".glb"));
    const Scene point = test::with_far_point(sun, k_far);
    RenderResult a, b;
    std::string why;
    bool ok = gpu_render(sun, settings(size, spp, 41), a, why);
    REQUIRE_GPU(ok ? &a : nullptr, why);
    ASSERT_TRUE(gpu_render(point, settings(size, spp, 42), b, why)) << why;
    test::expect_same_light(a, b, name + " sun vs far point (vulkan)");
    RenderResult c = cpu::CpuRenderer(sun, settings(size, spp, 43)).render();
    test::expect_same_light(a, c, name + " sun, vulkan vs cpu");
}

} // namespace

TEST(GpuDirectionalLight, FlatSlabEqualsTheFarPointLightAndTheCpu) { sun_on_gpu("flat_slab", 16, 16); }

TEST(GpuDirectionalLight, TeapotEqualsTheFarPointLightAndTheCpu) { sun_on_gpu("teapot", 16, 16); }

TEST(GpuSpotLight, ConeCoveringTheBoundaryEqualsThePointLightAndAwayIsBlack) {
    const Scene point = load_scene(k_assets + "teapot.glb");
    RenderResult p, s, away;
    std::string why;
    bool ok = gpu_render(point, settings(16, 2, 5), p, why);
    REQUIRE_GPU(ok ? &p : nullptr, why);
    // Inside the inner cone the falloff is exactly 1: the same image, seed for seed.
    ASSERT_TRUE(gpu_render(test::with_spot(point, 1.5, 2.0), settings(16, 2, 5), s, why)) << why;
    EXPECT_GT(test::image_mean(p.mean), 0.0);
    EXPECT_EQ(s.mean.rgb, p.mean.rgb);
    ASSERT_TRUE(gpu_render(test::with_spot(point, 0.25, 0.5, true), settings(16, 2, 6), away, why)) << why;
    EXPECT_EQ(test::image_mean(away.mean), 0.0);
}

} // namespace snell
