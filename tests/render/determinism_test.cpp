// The CPU reference is deterministic for a given seed whatever the thread count, and the seed matters.
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"

#include <gtest/gtest.h>

namespace snell {

TEST(Determinism, SameSeedSameImageOnAnyThreadCount) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/teapot.glb");
    RenderSettings s;
    s.width = 40, s.height = 32, s.spp = 3, s.seed = 11;
    s.threads = 1;
    RenderResult one = cpu::CpuRenderer(scene, s).render();
    s.threads = 3;
    RenderResult three = cpu::CpuRenderer(scene, s).render();
    EXPECT_EQ(one.mean.rgb, three.mean.rgb);
    EXPECT_EQ(one.variance.rgb, three.variance.rgb);
    s.seed = 12;
    RenderResult other = cpu::CpuRenderer(scene, s).render();
    EXPECT_NE(one.mean.rgb, other.mean.rgb);
    double sum = 0;
    for (float v : one.mean.rgb) sum += v;
    EXPECT_GT(sum, 0.0);
}

TEST(Determinism, CancelKeepsWholePassesOnly) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    RenderSettings s;
    s.width = 16, s.height = 16, s.spp = 1000;
    std::atomic<bool> cancel{false};
    cpu::CpuRenderer r(scene, s);
    RenderResult res = r.render(
        [&](double, uint32_t spp) {
            if (spp == 5) cancel = true;
        },
        &cancel);
    EXPECT_TRUE(res.interrupted);
    EXPECT_EQ(res.spp, 5u);
    s.spp = 5;
    RenderResult full = cpu::CpuRenderer(scene, s).render();
    EXPECT_EQ(res.mean.rgb, full.mean.rgb);  // the partial image equals a 5-spp render
}

}  // namespace snell
