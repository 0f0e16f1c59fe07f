// The Vulkan context's fence timeout: a dispatch that runs past it ends the render with a one-line snell::Error
// after the device has finished with the work, never with a crash (lavapipe's worker thread crashed when the
// command buffer it was running was freed and its buffers destroyed on the timeout's unwinding); a pipeline's first
// dispatch, where lavapipe compiles it, is exempt from the timeout.
#include "core/error.h"
#include "gpu/gpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/vulkan_gate.h"

#include <gtest/gtest.h>
#include <string>

namespace snell {

TEST(GpuTimeout, ADispatchPastTheTimeoutIsAnErrorNotACrash) {
    if (!test::vulkan_absence().empty()) SNELL_VULKAN_UNAVAILABLE(test::vulkan_absence());
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/pool.glb");
    RenderSettings s;
    s.width = s.height = 32;
    s.spp = 2;
    gpu::ContextOptions options;
    options.timeout_ns = 1;  // every dispatch that does any work runs past 1 ns
    // Construction builds the pipeline and its warm-up dispatch, which waits without the timeout: it must succeed.
    gpu::GpuRenderer r(scene, s, options);
    try {
        r.render();
        FAIL() << "a render whose dispatches all ran past a 1 ns timeout succeeded";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("did not finish within"), std::string::npos) << e.what();
    }
}

}  // namespace snell
