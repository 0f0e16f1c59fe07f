// When a test that needs Vulkan may skip (issue 12): only on a machine with no Vulkan at all, and never with
// SNELL_REQUIRE_VULKAN=1 (tests/ci.sh sets it). A missing validation layer, a vk_check failure or a pipeline
// that does not build on a machine that has a device is a failure, whatever its message says.
#pragma once

#include "core/error.h"
#include "gpu/vk_context.h"

#include <cstdlib>
#include <gtest/gtest.h>
#include <string>

namespace snell::test {

/// True when SNELL_REQUIRE_VULKAN=1: every test that needs Vulkan then fails instead of skipping.
inline bool vulkan_required() {
    const char* env = std::getenv("SNELL_REQUIRE_VULKAN");
    return env && std::string(env) == "1";
}

/// Why this machine has no Vulkan at all (no instance, or no Vulkan 1.2 device with a compute queue), or ""
/// when it has one. Probed once, without validation: only the absence of a driver or device excuses a skip.
inline const std::string& vulkan_absence() {
    static const std::string why = [] {
        try {
            for (const gpu::DeviceInfo& d : gpu::Context::enumerate_devices())
                if (d.has_compute && d.api_version >= VK_API_VERSION_1_2) return std::string();
            return std::string("no Vulkan 1.2 device with a compute queue");
        } catch (const Error& e) {
            return std::string(e.what());
        }
    }();
    return why;
}

}  // namespace snell::test

/// Ends the calling test when its Vulkan context or renderer could not be made (`failure` says why): a skip
/// only where this machine has no Vulkan at all and SNELL_REQUIRE_VULKAN is not 1, a failure otherwise.
#define SNELL_VULKAN_UNAVAILABLE(failure)                                                                        \
    do {                                                                                                         \
        if (snell::test::vulkan_required()) FAIL() << "SNELL_REQUIRE_VULKAN=1 and Vulkan failed: " << (failure); \
        if (!snell::test::vulkan_absence().empty())                                                              \
            GTEST_SKIP() << "no Vulkan on this machine (" << snell::test::vulkan_absence()                       \
                         << "); set SNELL_REQUIRE_VULKAN=1 to fail instead";                                     \
        FAIL() << "this machine has a Vulkan device, but: " << (failure);                                        \
    } while (0)
