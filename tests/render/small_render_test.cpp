// Every committed scene rendered by the CPU reference at a tiny size with the command line's defaults (integrate,
// Sobol, Fresnel split), on one thread and on three: the images are finite, lit, found connections, and are
// identical whatever the thread count. Cheap enough (well under a second a scene in release) to be the render
// layer's run under ASan + UBSan and, with threads, under TSan (tests/CMakeLists.txt, the sanitize and tsan labels):
// every scene's loader path, trees, solver branches and transport run instrumented.
#include "core/image_compare.h"
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"

#include <gtest/gtest.h>
#include <string>

namespace snell {

namespace {

RenderSettings small_settings(uint32_t threads) {
    RenderSettings s;
    s.width = 12, s.height = 10;  // not a multiple of the 16-pixel tile: a partial tile on each edge
    s.spp = 2;                    // two, so the variance image is computed
    s.seed = 3;
    s.threads = threads;
    // The command line's defaults (app/render_options.cpp), not the struct's round-1 ones.
    s.sampler = Sampler::sobol;
    s.volume_estimator = VolumeEstimator::integrate;
    s.anchors = 4;
    s.split_depth = 1;
    return s;
}

}  // namespace

class SmallRender : public ::testing::TestWithParam<const char*> {};

TEST_P(SmallRender, FiniteLitAndIndependentOfTheThreadCount) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + GetParam() + ".glb");
    RenderResult one = cpu::CpuRenderer(scene, small_settings(1)).render();
    RenderResult three = cpu::CpuRenderer(scene, small_settings(3)).render();
    EXPECT_EQ(one.spp, 2u);
    EXPECT_EQ(count_nonfinite(one.mean), 0u);
    EXPECT_EQ(count_nonfinite(one.variance), 0u);
    double sum = 0;
    for (float v : one.mean.rgb) sum += v;
    EXPECT_GT(sum, 0.0) << "a black image";
    EXPECT_GT(one.stats.receivers, 0u);
    EXPECT_GT(one.stats.connections, 0u) << "no refraction connection found";
    // Each (pixel, sample) has its own RNG stream and the per-thread counters are summed: bit-identical images and
    // equal counts on any thread count (a race between workers shows here, and under TSan before it).
    EXPECT_EQ(one.mean.rgb, three.mean.rgb);
    EXPECT_EQ(one.variance.rgb, three.variance.rgb);
    EXPECT_EQ(one.stats.connections, three.stats.connections);
    EXPECT_EQ(one.stats.solver.roots, three.stats.solver.roots);
}

INSTANTIATE_TEST_SUITE_P(EveryCommittedScene, SmallRender,
                         ::testing::Values("cuboctahedron", "cuboctahedron_sphere_light", "teapot",
                                           "teapot_sphere_light", "amber", "glass_tile", "glass_tile_sphere_light",
                                           "glass_mosaic", "pool", "pool_sphere_light", "bumpy_sphere",
                                           "bumpy_sphere_sphere_light", "index_matched_box",
                                           "index_matched_box_sphere_light", "flat_slab", "flat_slab_sphere_light",
                                           "sphere_80", "sphere_1280", "sphere_1280_sphere_light", "sphere_20480"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

}  // namespace snell
