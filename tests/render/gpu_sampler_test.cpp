// The Vulkan renderer's Sobol sampler (shaders/lib/rng.glsl, twin of core/rng.h) and Fresnel split (transport.glsl,
// twin of trace_chain): each converges to the CPU's image (mean z-test with a power floor) and is quieter than
// round 1 at equal spp (two-seed noise).
#include "core/error.h"
#include "cpu/cpu_renderer.h"
#include "gpu/gpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/gpu_renderer_gate.h"
#include "tests/support/image_stats.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

namespace snell {

namespace {

using test::make_gpu;
using test::mean_z;
using test::two_seed_noise;

RenderSettings settings(int size, uint32_t spp, uint32_t seed, Sampler sampler, uint32_t split_depth = 0) {
    RenderSettings s;
    s.split_depth = split_depth;
    s.width = s.height = size;
    s.spp = spp;
    s.seed = seed;
    s.sampler = sampler;
    return s;
}

}  // namespace

TEST(GpuSampler, SobolConvergesToTheCpuImage) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    std::string why;
    // 40², not 32²: with the CPU's medium samples drawn from the Vulkan twin's per-segment streams (2026-12-24) the
    // 1% control gave |z| 3.65 at 32², short of its 4 (the variance images' σ of the mean is 0.27%, not < 0.25%).
    auto gpu = make_gpu(scene, settings(40, 256, 5, Sampler::sobol), why);
    REQUIRE_GPU(gpu, why);
    RenderResult g = gpu->render();
    RenderResult c = cpu::CpuRenderer(scene, settings(40, 256, 6, Sampler::sobol)).render();
    const double z = mean_z(g, c), z_biased = mean_z(g, c, 1.01);
    std::printf("gpu sobol vs cpu sobol: mean z %.2f, with a 1%% bias %.2f\n", z, z_biased);
    // 4σ (a false failure is a 6e-5 event); the power floor: a 1% bias must fail the same test. (A Sobol image's
    // variance image over-states its error, which only makes this test more lenient, never a false failure.)
    EXPECT_LT(std::abs(z), 4.0);
    EXPECT_GT(std::abs(z_biased), 4.0) << "the test has no power at this sample count";
    EXPECT_EQ(gpu->read_counters().truncated, 0u);
}

TEST(GpuSampler, SobolIsQuieterThanIndependentAtEqualSpp) {
    // Measured on the teapot at 64², 16 spp: 22% two-seed noise with independent samples, 10% with Sobol. A broken
    // scramble (pairs correlated, or the sampler not reaching the shader) gives back the independent noise; 0.8×
    // leaves room for the noise of the noise estimate itself (about 2% relative on 12 288 pixel-channels).
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/teapot.glb");
    double noise[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        const Sampler sampler = k == 0 ? Sampler::independent : Sampler::sobol;
        std::string why;
        auto a = make_gpu(scene, settings(64, 16, 1, sampler), why);
        REQUIRE_GPU(a, why);
        Image ia = a->render().mean;
        auto b = make_gpu(scene, settings(64, 16, 2, sampler), why);
        REQUIRE_GPU(b, why);
        noise[k] = two_seed_noise(ia, b->render().mean);
    }
    std::printf("gpu two-seed noise: independent %.4f, sobol %.4f\n", noise[0], noise[1]);
    EXPECT_LT(noise[1], 0.8 * noise[0]);
}

TEST(GpuSplit, BothBranchesConvergeToTheCpuImageAndAreQuieter) {
    // The teapot (glass over a lit floor: the entry's reflected branch carries the room): GPU and CPU with both
    // branches at the first event agree in the mean (4σ, 1% power floor), and the GPU's two-seed noise drops
    // against its own Fresnel choice (measured 10.0% → 5.4% at 48², 16 spp with Sobol; 0.8× leaves room for the
    // noise of the noise estimate).
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/teapot.glb");
    std::string why;
    auto gpu = make_gpu(scene, settings(32, 128, 5, Sampler::sobol, 1), why);
    REQUIRE_GPU(gpu, why);
    RenderResult g = gpu->render();
    RenderResult c = cpu::CpuRenderer(scene, settings(32, 128, 6, Sampler::sobol, 1)).render();
    const double z = mean_z(g, c), z_biased = mean_z(g, c, 1.01);
    std::printf("gpu split vs cpu split: mean z %.2f, with a 1%% bias %.2f\n", z, z_biased);
    EXPECT_LT(std::abs(z), 4.0);
    EXPECT_GT(std::abs(z_biased), 4.0) << "the test has no power at this sample count";
    double noise[2] = {0, 0};
    for (uint32_t split = 0; split < 2; ++split) {
        auto a = make_gpu(scene, settings(48, 16, 1, Sampler::sobol, split), why);
        REQUIRE_GPU(a, why);
        Image ia = a->render().mean;
        auto b = make_gpu(scene, settings(48, 16, 2, Sampler::sobol, split), why);
        REQUIRE_GPU(b, why);
        noise[split] = two_seed_noise(ia, b->render().mean);
    }
    std::printf("gpu two-seed noise: Fresnel choice %.4f, both branches %.4f\n", noise[0], noise[1]);
    EXPECT_LT(noise[1], 0.8 * noise[0]);
}

TEST(GpuSplit, DeeperThanItsStackIsRefused) {
    if (!test::vulkan_absence().empty()) SNELL_VULKAN_UNAVAILABLE(test::vulkan_absence());  // the device comes first
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    RenderSettings s = settings(8, 1, 0, Sampler::sobol, 4);
    try {
        gpu::GpuRenderer r(scene, s);
        FAIL() << "split depth 4 was accepted by the Vulkan renderer";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--split-depth"), std::string::npos) << e.what();
    }
}

}  // namespace snell
