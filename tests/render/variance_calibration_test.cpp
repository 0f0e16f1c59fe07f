// The CPU renderer's variance images are calibrated: z-scores of the difference of two seeds' renders of a
// flat-boundary scene, each divided by √(var_a + var_b), have unit standard deviation. Every z-test of the
// render layer rests on this; the Vulkan twin of this test is in gpu_render_test.cpp.
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/render_compare.h"

#include <cstdio>
#include <gtest/gtest.h>

namespace snell {

TEST(VarianceCalibration, CpuZScoresOfTwoSeedsHaveUnitSpread) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/flat_slab.glb");
    RenderSettings s;  // the struct's defaults (the round-1 estimator) except size, samples and seed
    s.width = s.height = 32;
    s.spp = 64;
    s.seed = 101;
    RenderResult a = cpu::CpuRenderer(scene, s).render();
    s.seed = 102;
    RenderResult b = cpu::CpuRenderer(scene, s).render();
    test::ZSpread z = test::z_spread(a.mean, a.variance, b.mean, b.variance);
    std::printf("cpu flat slab: %zu pixel-channels, z mean %.3f sd %.3f\n", z.count, z.mean, z.sd);
    // 0.85–1.15 (issue 12): a variance image off by 30% (sd 1/√1.3 or √1.3) fails. With ~3000 pixel-channels
    // (the three channels of a grey scene are one draw, so ~1000 independent) the sd is known to ±2.5% (1σ),
    // and 64 samples per pixel make the variance estimate's own noise inflate it by only ~1% (a t with 126 dof).
    EXPECT_GT(z.count, 1500u);  // the slab fills most of the image
    EXPECT_GT(z.sd, 0.85);
    EXPECT_LT(z.sd, 1.15);
    // A mean z away from 0 would be a seed-dependent bias: 4 standard errors of ~1000 independent z.
    EXPECT_LT(std::abs(z.mean), 4.0 / std::sqrt(1000.0));
}

}  // namespace snell
