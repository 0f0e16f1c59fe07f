// The Vulkan renderer against the CPU reference (testing.md layers 5c, 5d, 7): every committed scene agrees
// per pixel (Šidák-corrected z-test) and in the image mean (paired with a CPU render of the same samples, with the
// power to see a 1% bias on every scene), with no NaN/Inf; no invocation reaches lavapipe's
// loop budget; the accumulation API restarts cleanly. Stored baselines per backend class (5d) are in
// gpu_baseline_test.cpp. Skipped only on a machine with no Vulkan at all, and failed there too under
// SNELL_REQUIRE_VULKAN=1 (tests/support/vulkan_gate.h).
#include "core/error.h"
#include "core/image_compare.h"
#include "cpu/cpu_renderer.h"
#include "gpu/gpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/render_compare.h"
#include "tests/support/gpu_renderer_gate.h"
#include "tests/support/vulkan_gate.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <gtest/gtest.h>

namespace snell {

namespace {

const std::string k_assets = std::string(SNELL_SOURCE_DIR) + "/assets/";

using test::make_gpu;

struct Case {
    const char* scene;
    int size;
    uint32_t spp;
    uint32_t volume_samples;
};

/// The twins' image means may differ by this fraction of the mean (issue 10 item 3's bound), or by 4 paired σ.
constexpr double k_twin_mean_floor = 0.003;
/// The largest paired σ of a mean, relative to it, at which the mean test is held to have power: a 1% bias is then
/// ≥ 5σ, so the 1.01-scaled control fails max(0.3%, 4σ) with room even when the twins differ by the 0.3% floor.
constexpr double k_paired_sigma_bound = 0.0015;

void gpu_matches_cpu(const Case& c) {
    Scene scene = load_scene(k_assets + c.scene + ".glb");
    RenderSettings s;
    s.width = s.height = c.size;
    s.spp = c.spp;
    s.volume_samples = c.volume_samples;
    s.seed = 21;
    std::string why;
    auto gpu = make_gpu(scene, s, why);
    REQUIRE_GPU(gpu, why);
    RenderResult g = gpu->render();
    gpu::GpuCounters counters = gpu->read_counters();
    s.seed = 22;
    RenderResult cpu = cpu::CpuRenderer(scene, s).render();
    std::printf("%s: gpu %.2fs (max loop %u, budget hits %u of %u invocations) cpu %.2fs\n", c.scene, g.seconds,
                counters.max_loop, counters.budget_hits, c.size * c.size * c.spp, cpu.seconds);
    EXPECT_EQ(count_nonfinite(g.mean), 0u) << c.scene;
    // lavapipe must never cut an invocation short (that would be a silent wrong image)...
    EXPECT_EQ(counters.truncated, 0u) << c.scene << ": the driver truncated invocations";
    // ...and the solver's own budget stops (reported, roots lost) happen only on sphere_80, whose 80 triangles turn
    // their normals by ~25° each: a handful of fold receivers there need more than one invocation's budget
    // (measured 2 of 32 768). Every other committed scene stays well inside it.
    if (std::string(c.scene) == "sphere_80")
        EXPECT_LE(counters.budget_hits, uint32_t(c.size * c.size * c.spp) / 1000) << c.scene;
    else EXPECT_EQ(counters.budget_hits, 0u) << c.scene << ": invocations reached the loop budget";
    EXPECT_LT(counters.max_loop, 65535u) << c.scene;
    EXPECT_EQ(gpu->context().validation_message_count(), 0u) << c.scene << ": validation-layer messages";
    // Per pixel z-test against an independent CPU render (seed 22).
    test::StatCompare z = test::compare_statistically(g.mean, g.variance, cpu.mean, cpu.variance, 1);
    std::printf("  %s\n", z.report().c_str());
    EXPECT_GE(z.pass_fraction, 0.9975) << c.scene << ": " << z.report();
    // The image means, paired (issue 12 item 5): the twins draw the same random numbers for a pixel, sample and seed,
    // so a CPU render at the GPU's own seed differs from it only where the twins' arithmetic does, and the paired
    // standard error σ (render_compare.h) is far below the independent one (0.85–1.6% on the scenes that had only
    // the 1% floor before). Each channel's mean within max(0.3%, 4σ) — 0.3% is issue 10 item 3's bound for the
    // twin, under which the twins may differ for reasons left alone (f32 decisions near folds) — with the power to
    // see a 1% bias: σ ≤ k_paired_sigma_bound of the mean on every scene, and the GPU image scaled by 1.01 fails.
    s.seed = 21;
    RenderResult cpu_paired = cpu::CpuRenderer(scene, s).render();
    test::PairedMean paired = test::compare_paired_means(g.mean, cpu_paired.mean);
    std::printf("  %s: %s\n", c.scene, paired.report().c_str());
    EXPECT_LE(paired.max_relative_sigma(), k_paired_sigma_bound)
        << c.scene << ": the mean test lost its power (more samples needed): " << paired.report();
    EXPECT_TRUE(paired.within(k_twin_mean_floor, 4))
        << c.scene << ": GPU and CPU image means differ: " << paired.report();
    test::PairedMean biased = test::compare_paired_means(test::scaled(g.mean, 1.01), cpu_paired.mean);
    EXPECT_FALSE(biased.within(k_twin_mean_floor, 4)) << c.scene << ": a 1% bias passes the mean test";
    if (z.pass_fraction < 0.9975) test::write_failure_images(std::string("gpu_vs_cpu_") + c.scene, g.mean, cpu.mean);
}

}  // namespace

class GpuVsCpu : public ::testing::TestWithParam<Case> {};

TEST_P(GpuVsCpu, AgreesStatistically) { gpu_matches_cpu(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    EveryCommittedScene, GpuVsCpu,
    ::testing::Values(Case{"cuboctahedron", 32, 32, 1}, Case{"cuboctahedron_sphere_light", 32, 32, 1},
                      Case{"teapot", 32, 32, 1}, Case{"teapot_sphere_light", 32, 32, 1}, Case{"amber", 32, 32, 1},
                      Case{"glass_tile", 32, 32, 1}, Case{"glass_tile_sphere_light", 32, 32, 1},
                      Case{"glass_mosaic", 32, 32, 1}, Case{"pool", 32, 32, 1}, Case{"pool_sphere_light", 32, 16, 1},
                      Case{"bumpy_sphere", 32, 16, 1}, Case{"bumpy_sphere_sphere_light", 32, 16, 1},
                      Case{"index_matched_box", 32, 32, 1}, Case{"index_matched_box_sphere_light", 32, 32, 1},
                      Case{"flat_slab", 32, 32, 1}, Case{"flat_slab_sphere_light", 32, 32, 1},
                      Case{"sphere_80", 32, 32, 1}, Case{"sphere_1280", 32, 16, 1},
                      Case{"sphere_1280_sphere_light", 32, 16, 1}, Case{"sphere_20480", 32, 16, 1}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.scene); });

TEST(GpuRenderer, VolumeStrataSplitAcrossDispatchesMatchOneChunk) {
    // Ten strata run as chunks of four: the same estimator as the CPU's ten stratified samples.
    gpu_matches_cpu({"cuboctahedron", 24, 16, 10});
}

TEST(GpuRenderer, VarianceCalibrationZScoresOfTwoSeedsHaveUnitSpread) {
    // The Vulkan twin of VarianceCalibration.CpuZScoresOfTwoSeedsHaveUnitSpread (variance_calibration_test.cpp):
    // the `--variance` image is what every GPU z-test divides by, so it must be calibrated on its own.
    Scene scene = load_scene(k_assets + "flat_slab.glb");
    RenderSettings s;  // the struct's defaults (the round-1 estimator) except size, samples and seed
    s.width = s.height = 32;
    s.spp = 64;
    s.seed = 101;
    std::string why;
    auto gpu = make_gpu(scene, s, why);
    REQUIRE_GPU(gpu, why);
    RenderResult a = gpu->render();
    s.seed = 102;
    auto second = make_gpu(scene, s, why);
    REQUIRE_GPU(second, why);
    RenderResult b = second->render();
    test::ZSpread z = test::z_spread(a.mean, a.variance, b.mean, b.variance);
    std::printf("vulkan flat slab: %zu pixel-channels, z mean %.3f sd %.3f\n", z.count, z.mean, z.sd);
    // The same bounds and argument as the CPU test: 0.85–1.15 catches a variance off by 30%; ~1000 independent
    // z know the sd to ±2.5%; 64 samples per pixel inflate it by ~1% through the variance estimate's own noise.
    EXPECT_GT(z.count, 1500u);
    EXPECT_GT(z.sd, 0.85);
    EXPECT_LT(z.sd, 1.15);
    EXPECT_LT(std::abs(z.mean), 4.0 / std::sqrt(1000.0));  // 4 standard errors of ~1000 independent z
    EXPECT_EQ(gpu->context().validation_message_count(), 0u);
}

TEST(GpuRenderer, AccumulationRestartsAndIsDeterministic) {
    Scene scene = load_scene(k_assets + "cuboctahedron.glb");
    RenderSettings s;
    s.width = 20, s.height = 16, s.spp = 3, s.seed = 5;
    std::string why;
    auto gpu = make_gpu(scene, s, why);
    REQUIRE_GPU(gpu, why);
    gpu->add_samples(3);
    Image first = gpu->read_mean();
    EXPECT_EQ(gpu->samples(), 3u);
    gpu->reset();
    EXPECT_EQ(gpu->samples(), 0u);
    gpu->add_samples(3);
    Image second = gpu->read_mean();
    // Same seed, same samples: the counter-based RNG makes the GPU image reproducible (same device).
    EXPECT_EQ(first.rgb, second.rgb);
    double sum = 0;
    for (float v : first.rgb) sum += v;
    EXPECT_GT(sum, 0.0);
    // work_for continues a pass across calls.
    gpu->reset();
    uint32_t passes = 0;
    for (int i = 0; i < 1000 && passes < 2; ++i) passes += gpu->work_for(0.001);
    EXPECT_EQ(gpu->samples(), 2u);
}

TEST(GpuRenderer, MethodSwitchAndLightMoveRestart) {
    Scene scene = load_scene(k_assets + "glass_tile.glb");
    RenderSettings s;
    s.width = 16, s.height = 16, s.spp = 2;
    std::string why;
    auto gpu = make_gpu(scene, s, why);
    REQUIRE_GPU(gpu, why);
    gpu->add_samples(2);
    Image walter = gpu->read_mean();
    gpu->set_method(Method::naive);
    EXPECT_EQ(gpu->samples(), 0u);
    gpu->add_samples(2);
    Image naive = gpu->read_mean();
    EXPECT_NE(walter.rgb, naive.rgb);
    scene.lights[0].position += glm::dvec3(0.05, 0.0, 0.0);
    gpu->update_scene(scene);
    EXPECT_EQ(gpu->samples(), 0u);
}

}  // namespace snell
