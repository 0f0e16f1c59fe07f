// Making a Vulkan renderer in a test: nullptr with the reason when it cannot be made, and REQUIRE_GPU to end the
// test then (a skip only where the machine has no Vulkan at all: tests/support/vulkan_gate.h).
#pragma once

#include "core/error.h"
#include "gpu/gpu_renderer.h"
#include "tests/support/vulkan_gate.h"

#include <gtest/gtest.h>
#include <memory>
#include <string>

namespace snell::test {

/// A renderer, or nullptr with `why` set when no renderer could be made (REQUIRE_GPU then skips or fails).
inline std::unique_ptr<gpu::GpuRenderer> make_gpu(const Scene& scene, const RenderSettings& s, std::string& why) {
    try {
        return std::make_unique<gpu::GpuRenderer>(scene, s);
    } catch (const Error& e) {
        why = e.what();
        return nullptr;
    }
}

/// A Vulkan render with the checks every GPU render test makes: no loop-budget stop, no truncation, no validation
/// message. False (and `why`) without Vulkan.
inline bool checked_gpu_render(const Scene& scene, const RenderSettings& s, RenderResult& out, std::string& why) {
    auto gpu = make_gpu(scene, s, why);
    if (!gpu) return false;
    out = gpu->render();
    gpu::GpuCounters counters = gpu->read_counters();
    EXPECT_EQ(counters.budget_hits, 0u) << "invocations reached the loop budget";
    EXPECT_EQ(counters.truncated, 0u) << "the driver truncated invocations";
    EXPECT_EQ(gpu->context().validation_message_count(), 0u) << "validation-layer messages";
    return true;
}

}  // namespace snell::test

/// Ends the test unless `ptr` holds a renderer: a skip only where this machine has no Vulkan at all.
#define REQUIRE_GPU(ptr, why) \
    if (!(ptr)) SNELL_VULKAN_UNAVAILABLE(why)
