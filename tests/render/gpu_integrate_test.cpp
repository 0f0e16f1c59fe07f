// The Vulkan twin of walter's `integrate` (shaders/lib/solver/root_curve.glsl, transport.glsl integrate_segment):
// it converges to the CPU's integrate image on flat and shading-normal boundaries (mean z-test with a 1% power
// floor), traces pieces without cutting them or running into lavapipe's loop budget, is quieter than the point
// samples at equal spp, and has no fireflies where an edge bracket once sent a piece's end far off the segment.
#include "cpu/cpu_renderer.h"
#include "gpu/gpu_renderer.h"
#include "gpu/gpu_scene.h"
#include "scene/gltf_loader.h"
#include "tests/support/gpu_renderer_gate.h"
#include "tests/support/image_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <gtest/gtest.h>

namespace snell {

namespace {

using test::image_mean;
using test::make_gpu;
using test::mean_z;
using test::two_seed_noise;

RenderSettings settings(int size, uint32_t spp, uint32_t seed, VolumeEstimator e) {
    RenderSettings s;
    s.width = s.height = size;
    s.spp = spp;
    s.seed = seed;
    s.sampler = Sampler::sobol;
    s.split_depth = 1;
    s.volume_estimator = e;
    s.anchors = 4;
    return s;
}

struct Case {
    const char* scene;
    int size;
    uint32_t spp;
};

class GpuIntegrate : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(GpuIntegrate, ConvergesToTheCpuIntegrate) {
    const Case& k = GetParam();
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + k.scene + ".glb");
    std::string why;
    auto gpu = make_gpu(scene, settings(k.size, k.spp, 5, VolumeEstimator::integrate), why);
    REQUIRE_GPU(gpu, why);
    RenderResult g = gpu->render();
    RenderResult c = cpu::CpuRenderer(scene, settings(k.size, k.spp, 6, VolumeEstimator::integrate)).render();
    const double z = mean_z(g, c), z_biased = mean_z(g, c, 1.01);
    std::printf("%s: gpu/cpu integrate mean ratio %.5f, z %.2f, with a 1%% bias %.2f; gpu half pieces %llu, nodes "
                "%llu, cut %llu, max loop %u\n",
                k.scene, image_mean(g.mean) / image_mean(c.mean), z, z_biased,
                (unsigned long long)g.stats.solver.pieces_traced, (unsigned long long)g.stats.solver.piece_nodes,
                (unsigned long long)g.stats.solver.piece_ends[3], g.gpu_max_loop);
    // 4σ (a false failure is a 6e-5 event); the power floor: a 1% bias must fail the same test.
    EXPECT_LT(std::abs(z), 4.0);
    EXPECT_GT(std::abs(z_biased), 4.0) << "the test has no power at this sample count";
    // The GPU path ran (pieces were traced), none was cut by the node cap or the loop budget, and lavapipe cut no
    // invocation short.
    EXPECT_GT(g.stats.solver.pieces_traced, 0u);
    EXPECT_EQ(g.stats.solver.piece_ends[3], 0u);
    EXPECT_EQ(g.gpu_budget_hits, 0u);
    EXPECT_EQ(g.gpu_truncated, 0u);
}

// Sizes and sample counts give the 1% power floor on each: flat facets with edge ends (cuboctahedron), a flat box
// over a floor (glass tile), and a shading-normal water surface whose pieces cross triangles (Pool).
INSTANTIATE_TEST_SUITE_P(Scenes, GpuIntegrate,
                         ::testing::Values(Case{"cuboctahedron", 32, 128}, Case{"glass_tile", 32, 64},
                                           Case{"pool", 16, 128}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.scene); });

TEST(GpuIntegrateNoise, QuieterThanPointSamplesAtEqualSpp) {
    // Measured on the cuboctahedron at 48², 8 spp with Sobol and the split: two-seed noise ~4% with integrate
    // against ~15% with point samples (docs/benchmarks.md §5). 0.5× leaves room for the noise of the noise estimate
    // and still fails if the pieces were not integrated (then integrate is sample with 4 anchors: about 0.5×·√… no
    // better than 4 point samples, which is ≥ 0.5× of one).
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    double noise[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        const VolumeEstimator e = k == 0 ? VolumeEstimator::sample : VolumeEstimator::integrate;
        std::string why;
        auto a = make_gpu(scene, settings(48, 8, 1, e), why);
        REQUIRE_GPU(a, why);
        Image ia = a->render().mean;
        auto b = make_gpu(scene, settings(48, 8, 2, e), why);
        REQUIRE_GPU(b, why);
        noise[k] = two_seed_noise(ia, b->render().mean);
    }
    std::printf("gpu two-seed noise: sample %.4f, integrate %.4f\n", noise[0], noise[1]);
    EXPECT_LT(noise[1], 0.5 * noise[0]);
}

TEST(GpuIntegrateNoise, NoNoisierThanTheCpuAtEqualSpp) {
    // Issue 10 item 3's noise bound: at equal spp the Vulkan twin's two-seed noise within 20% of the CPU's, with the
    // command line's sampling (Sobol, the split) on a scene where `auto` picks each estimator. Measured 2026-12-24
    // (lavapipe, f64 root confirmation): sphere_1280 integrate at 24², 8 spp, seeds 1–2: CPU 3.41%, Vulkan 3.64%
    // (1.07; seeds 3–4: 1.12); cuboctahedron sample at 32², 16 spp: 1.07 (1.02); at 48², 16 spp over seeds 1–4
    // (tests/bench/vulkan_twin.sh, docs/benchmarks.md §5.1): 0.93 and 0.97. The seeds are fixed, so the test is
    // deterministic; its bound is the issue's. Before the f64 confirmation, sphere_1280's ratio was 3.5 (ghost roots).
    struct NoiseCase {
        const char* scene;
        int size;
        uint32_t spp;
        VolumeEstimator e;
    };
    for (const NoiseCase& k : {NoiseCase{"sphere_1280", 24, 8, VolumeEstimator::integrate},
                               NoiseCase{"cuboctahedron", 32, 16, VolumeEstimator::sample}}) {
        Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + k.scene + ".glb");
        Image g[2], c[2];
        for (uint32_t seed : {1u, 2u}) {
            std::string why;
            auto gpu = make_gpu(scene, settings(k.size, k.spp, seed, k.e), why);
            REQUIRE_GPU(gpu, why);
            g[seed - 1] = gpu->render().mean;
            c[seed - 1] = cpu::CpuRenderer(scene, settings(k.size, k.spp, seed, k.e)).render().mean;
        }
        const double ng = two_seed_noise(g[0], g[1]), nc = two_seed_noise(c[0], c[1]);
        std::printf("%s: two-seed noise cpu %.4f, vulkan %.4f, ratio %.3f\n", k.scene, nc, ng, ng / nc);
        EXPECT_LT(ng, 1.2 * nc) << k.scene << ": the Vulkan twin is noisier than the CPU at equal spp";
    }
}

TEST(GpuIntegrateNoise, NoFireflyWhereAnEdgeBracketMissed) {
    // The cuboctahedron at 64², 16 spp, seed 1: before the edge bracket's secant was kept inside its bracket, a
    // root leaving through an unowned edge band ended its piece at t = −4.4 and one pixel read 154 against an image
    // maximum of 0.07 with point samples. The same pixels' point-sample image bounds every integrate pixel within
    // a factor 10 (a smooth estimator of the same integrand; the brightest pixels are caustic, measured 1.0–1.1×).
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    std::string why;
    auto a = make_gpu(scene, settings(64, 16, 1, VolumeEstimator::integrate), why);
    REQUIRE_GPU(a, why);
    auto b = make_gpu(scene, settings(64, 16, 1, VolumeEstimator::sample), why);
    REQUIRE_GPU(b, why);
    const Image ia = a->render().mean, ib = b->render().mean;
    const float max_a = *std::max_element(ia.rgb.begin(), ia.rgb.end());
    const float max_b = *std::max_element(ib.rgb.begin(), ib.rgb.end());
    std::printf("largest pixel-channel: integrate %.4f, sample %.4f\n", max_a, max_b);
    EXPECT_LT(max_a, 10.0f * max_b);
}

}  // namespace snell

namespace snell {

namespace {

/// Sets an environment variable for one scope (the renderer reads its SNELL_* switches when it builds the pipeline).
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : m_name(name) {
        if (const char* was = std::getenv(name)) m_saved = was, m_had = true;
        setenv(name, value, 1);
    }
    ~ScopedEnv() {
        if (m_had) setenv(m_name, m_saved.c_str(), 1);
        else unsetenv(m_name);
    }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

private:
    const char* m_name;
    std::string m_saved;
    bool m_had = false;
};

/// A Vulkan render with one SNELL_* switch set while the renderer is built and runs (some are read per dispatch);
/// false with `why` set when no renderer could be made.
bool render_with(const char* name, const char* value, const Scene& scene, const RenderSettings& s, RenderResult& out,
                 std::string& why) {
    ScopedEnv env(name, value);
    auto gpu = make_gpu(scene, s, why);
    if (!gpu) return false;
    out = gpu->render();
    return true;
}

}  // namespace

TEST(GpuLoopBudget, TheGroupCountBoundsTheDriversAndTheTruncationProbeIsLive) {
    // lavapipe's loop limit counts a SIMD group of 8 invocations' loop passes (render.comp). The bumpy sphere at 16²,
    // 1 spp with each anchor's roots in one dispatch (SNELL_GPU_ROOT_SLOTS=1; the default 3 spreads them over three,
    // and then no group reaches the budget here) has groups at the budget. (1) The audit measures what the driver
    // counted for every group against the group's own count: the shortfall must fit in the margin between
    // SNELL_LOOP_BUDGET and the driver's 65 535 (it was up to 24 000 before each BVH pass paid its leaf loop's final
    // pass; 2 200–2 600 since, from the eye chain's masked passes), and no invocation may be truncated. (2) The
    // control: with the per-invocation budget of before (SNELL_GROUP_LOOP_BUDGET=0) the same render has truncated
    // invocations (16 measured), and the probe sees them: a detector that cannot fire would pass (1) on anything.
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/bumpy_sphere.glb");
    const RenderSettings s = settings(16, 1, 5, VolumeEstimator::integrate);
    std::string why;
    RenderResult audited, control;
    ScopedEnv one_slot("SNELL_GPU_ROOT_SLOTS", "1");
    REQUIRE_GPU(render_with("SNELL_LOOP_AUDIT", "1", scene, s, audited, why), why);
    if (audited.gpu_max_group_loop == 0) GTEST_SKIP() << "not lavapipe: this device has no group loop limit to audit";
    REQUIRE_GPU(render_with("SNELL_GROUP_LOOP_BUDGET", "0", scene, s, control, why), why);
    std::printf("audited: group count %u, driver beyond it %u, budget hits %u, truncated %u; per-invocation budget: "
                "truncated %u\n",
                audited.gpu_max_group_loop, audited.gpu_loop_undercount, audited.gpu_budget_hits, audited.gpu_truncated,
                control.gpu_truncated);
    EXPECT_GT(audited.gpu_max_group_loop, 0u);
    EXPECT_LT(audited.gpu_loop_undercount, 65535u - gpu_layout::SNELL_LOOP_BUDGET);
    EXPECT_EQ(audited.gpu_truncated, 0u);
    EXPECT_GT(control.gpu_truncated, 0u) << "the truncation probe did not fire where the driver cut invocations";
}

TEST(GpuLoopBudget, RootSlotsSplitTheWorkWithoutChangingIt) {
    // The roots of each anchor spread over M dispatches (SNELL_GPU_ROOT_SLOTS, 3 by default on shading-normal
    // boundaries) are the same estimator as one dispatch: the Pool at 16², 4 spp has no budget hit either way, so the
    // images may differ only by the order in which the partial sums are added (float rounding: 1e-5 relative on the
    // image mean, 1e-3 on the worst pixel-channel, both far below the noise). A slot that dropped or doubled a share of
    // the roots moves the mean by percents.
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/pool.glb");
    const RenderSettings s = settings(16, 4, 3, VolumeEstimator::integrate);
    std::string why;
    RenderResult one, three;
    REQUIRE_GPU(render_with("SNELL_GPU_ROOT_SLOTS", "1", scene, s, one, why), why);
    REQUIRE_GPU(render_with("SNELL_GPU_ROOT_SLOTS", "3", scene, s, three, why), why);
    ASSERT_EQ(one.gpu_budget_hits, 0u);
    ASSERT_EQ(three.gpu_budget_hits, 0u);
    double worst = 0;
    for (size_t i = 0; i < one.mean.rgb.size(); ++i)
        worst = std::max(worst, double(std::abs(one.mean.rgb[i] - three.mean.rgb[i])) /
                                    std::max(1e-3, double(std::abs(one.mean.rgb[i]))));
    const double ratio = image_mean(three.mean) / image_mean(one.mean);
    std::printf("pool: 3 root slots / 1, image mean %.7f, worst pixel-channel relative difference %.2e\n", ratio,
                worst);
    EXPECT_GT(image_mean(one.mean), 0.0);
    EXPECT_NEAR(ratio, 1.0, 1e-5);
    EXPECT_LT(worst, 1e-3);
}

}  // namespace snell
