// Negative controls of the sanitizer runs (issue 12 item 6): one deliberate fault per sanitizer, each DISABLED so
// that ordinary runs never execute it, run only by the asan and tsan presets' expect-failure entries
// (tests/CMakeLists.txt), which pass when the sanitizer stops the process with its report. They show that the
// instrumented binaries really are instrumented, that the options make a report fatal, and (TSan) that the Embree
// suppression does not hide a race in our own code while Embree is in use.
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"

#include <cstdint>
#include <gtest/gtest.h>
#include <memory>
#include <thread>

namespace snell {

TEST(SanitizerControl, DISABLED_HeapBufferOverflowStopsAsan) {
    volatile size_t n = 4;  // volatile: the compiler must not prove the access out of bounds and drop it
    std::unique_ptr<int[]> a(new int[n]);
    a[n] = 1;
    EXPECT_NE(a[0], 2);
}

TEST(SanitizerControl, DISABLED_SignedOverflowStopsUbsan) {
    volatile int32_t big = INT32_MAX;
    int32_t sum = big + 1;
    EXPECT_NE(sum, 0);
}

TEST(SanitizerControl, DISABLED_TwoThreadsSharingOneRenderStatsStopTsan) {
    // The misuse the CPU renderer avoids with per-thread counters: two workers tracing eye samples into one
    // RenderStats. The racing increments are in our transport code, between calls into Embree.
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/cuboctahedron.glb");
    RenderSettings s;
    s.width = s.height = 8;
    cpu::CpuRenderer renderer(scene, s);
    RenderStats shared;
    auto work = [&](int row) {
        for (int x = 0; x < s.width; ++x) renderer.sample(x, row, 0, shared);
    };
    std::thread a(work, 3), b(work, 4);
    a.join(), b.join();
    EXPECT_GT(shared.receivers, 0u);
}

}  // namespace snell
