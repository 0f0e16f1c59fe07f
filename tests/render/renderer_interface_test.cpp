// The renderer interface (render/renderer.h): both backends behind make_renderer render the same settings with the
// same `auto` choice and result type, report their device, and refuse what their backend cannot run before any work.
#include "core/error.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/render_compare.h"
#include "tests/support/vulkan_gate.h"

#include <gtest/gtest.h>

namespace snell {

TEST(RendererInterface, BothBackendsRenderTheSameSamplesThroughIt) {
    // The cuboctahedron with the struct's defaults but `auto`: the pipeline GpuVsCpu/cuboctahedron compiles too (a
    // new pipeline variant costs lavapipe ~60–90 s cold: sphere_1280's integrate one took this test to 94 s in CI).
    const Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    RenderSettings rs;
    rs.width = rs.height = 16, rs.spp = 4, rs.seed = 3;
    rs.volume_estimator = VolumeEstimator::automatic;
    rs.curve_search = true;  // the command line's default: the CPU's alone, reported off by the Vulkan renderer
    auto cpu = make_renderer(Backend::cpu, scene, rs);
    std::unique_ptr<Renderer> gpu;
    try {
        gpu = make_renderer(Backend::vulkan, scene, rs);
    } catch (const Error& e) {
        SNELL_VULKAN_UNAVAILABLE(e.what());
    }
    // `auto` resolved once per backend, by the same pilot: the flat-faceted cuboctahedron's pieces end at edges
    // only, so both sample (volume_choice_test.cpp checks the fold scenes' choice).
    EXPECT_EQ(cpu->settings().volume_estimator, VolumeEstimator::sample);
    EXPECT_EQ(gpu->settings().volume_estimator, VolumeEstimator::sample);
    EXPECT_TRUE(gpu->settings().volume_choice.automatic);
    EXPECT_TRUE(cpu->settings().curve_search);
    EXPECT_FALSE(gpu->settings().curve_search) << "Vulkan has no curve search: its settings must not claim one";
    EXPECT_NE(cpu->device_name().find("cpu"), std::string::npos);
    EXPECT_FALSE(gpu->device_name().empty());
    uint32_t passes = 0;
    RenderResult c = cpu->render([&](double, uint32_t) { ++passes; });
    RenderResult g = gpu->render();
    EXPECT_EQ(passes, rs.spp);
    EXPECT_EQ(c.spp, rs.spp);
    EXPECT_EQ(g.spp, rs.spp);
    EXPECT_EQ(c.device, cpu->device_name());
    EXPECT_EQ(g.device, gpu->device_name());
    // The same samples on both (one seed): the paired image means agree to the twin bound.
    const test::PairedMean pm = test::compare_paired_means(g.mean, c.mean);
    EXPECT_TRUE(pm.within(0.003, 4)) << pm.report();
}

TEST(RendererInterface, ACancelledRenderReturnsNoPassOnEitherBackend) {
    const Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    RenderSettings rs;
    rs.width = rs.height = 8, rs.spp = 4;
    const std::atomic<bool> cancel{true};
    for (Backend b : {Backend::cpu, Backend::vulkan}) {
        std::unique_ptr<Renderer> r;
        try {
            r = make_renderer(b, scene, rs);
        } catch (const Error& e) {
            SNELL_VULKAN_UNAVAILABLE(e.what());
        }
        RenderResult res = r->render({}, &cancel);
        EXPECT_TRUE(res.interrupted) << backend_name(b);
        EXPECT_EQ(res.spp, 0u) << backend_name(b) << ": a partial pass is discarded";
    }
}

TEST(RendererInterface, VulkanRefusesWhatItCannotRunBeforeThePilot) {
    const Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    RenderSettings rs;
    rs.volume_estimator = VolumeEstimator::automatic;
    rs.solver.oracle = solver::Oracle::guaranteed;
    try {
        make_renderer(Backend::vulkan, scene, rs);
        FAIL() << "the guaranteed oracle was accepted on Vulkan";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("runs on the CPU only"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(make_renderer(Backend::cpu, scene, rs));
}

}  // namespace snell
