// Negative controls of the validation checks (issue 12 item 2): each deliberate fault — a device object never
// destroyed, an instance object never destroyed, a copy of a dispatch's output with no barrier between them — must
// reach a context's validation log, including what the layer reports inside vkDestroyDevice and vkDestroyInstance,
// after the context is gone; the missing barrier only with synchronisation validation on. The messages these tests
// produce on purpose are excused from the binary's final check (tests/support/validation_check.h); each test
// asserts what they say first, so an unrelated message is not excused silently.
#include "gpu/vk_context.h"
#include "gpu/vk_resources.h"
#include "spirv/probe_trivial.h"
#include "tests/support/validation_check.h"
#include "tests/support/vulkan_gate.h"

#include <cstdlib>
#include <gtest/gtest.h>
#include <memory>
#include <string>
#include <vector>

namespace snell {

namespace {

/// A context under VK_LAYER_KHRONOS_validation whatever SNELL_VK_VALIDATION says, or nullptr with `why`.
std::unique_ptr<gpu::Context> validated_context(bool sync, std::string& why) {
    gpu::ContextOptions o;
    o.validation = true;
    o.sync_validation = sync;
    try {
        return std::make_unique<gpu::Context>(o);
    } catch (const Error& e) {
        why = e.what();
        return nullptr;
    }
}

#define REQUIRE_CONTEXT(ptr, why) \
    if (!(ptr)) SNELL_VULKAN_UNAVAILABLE(why)

/// How many of `messages` contain `needle`.
size_t count_containing(const std::vector<std::string>& messages, const std::string& needle) {
    size_t n = 0;
    for (const std::string& m : messages) n += m.find(needle) != std::string::npos;
    return n;
}

/// A dispatch of probe_trivial.comp (values[i] = 2 values[i] + 1) and a copy of its output to a second buffer in
/// one command buffer, with or without gpu::compute_barrier between them (the renderer's download path on a device
/// whose memory is not host-visible); returns the copied element 0 (from 1: 3). Compute to transfer, because
/// Debian 12's layer (1.3.239) reports no hazard between two dispatches without a barrier (measured: a dispatch
/// after vkCmdFillBuffer, and a copy or fill after a dispatch, are reported; a dispatch after a dispatch is not).
uint32_t dispatch_then_copy(gpu::Context& ctx, bool barrier) {
    const uint32_t count = 64;
    gpu::Buffer data(ctx, count * sizeof(uint32_t)), copy(ctx, count * sizeof(uint32_t));
    data.upload(std::vector<uint32_t>(count, 1u));
    gpu::ComputePipeline pipeline(ctx, spirv::probe_trivial.data, spirv::probe_trivial.size, 1, sizeof(uint32_t));
    pipeline.bind({&data});
    ctx.run_commands([&](VkCommandBuffer cb) {
        pipeline.record(cb, &count, 1);
        if (barrier) gpu::compute_barrier(cb);
        VkBufferCopy region{0, 0, count * sizeof(uint32_t)};
        vkCmdCopyBuffer(cb, data.handle(), copy.handle(), 1, &region);
    });
    uint32_t first = 0;
    copy.download(&first, sizeof first);
    return first;
}

}  // namespace

TEST(Validation, DeviceObjectLeakIsCountedAfterTheContextIsGone) {
    std::string why;
    auto ctx = validated_context(false, why);
    REQUIRE_CONTEXT(ctx, why);
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence leaked = VK_NULL_HANDLE;
    ASSERT_EQ(vkCreateFence(ctx->device(), &fi, nullptr, &leaked), VK_SUCCESS);
    std::shared_ptr<gpu::ValidationLog> log = ctx->validation_log();
    // Before destruction nothing is wrong yet: a check made here (the old one) passes with the leak.
    EXPECT_EQ(log->count(), 0u);
    ctx.reset();
    std::vector<std::string> messages = log->messages();
    // The object tracker names the leaked fence at vkDestroyDevice (VUID-vkDestroyDevice-device-00378).
    EXPECT_EQ(count_containing(messages, "VkFence"), 1u) << (messages.empty() ? "no message" : messages[0]);
    EXPECT_EQ(count_containing(messages, "has not been destroyed"), messages.size());
    test::excuse_validation_messages(messages.size());
}

TEST(Validation, InstanceObjectLeakIsCountedAtInstanceDestruction) {
    std::string why;
    auto ctx = validated_context(false, why);
    REQUIRE_CONTEXT(ctx, why);
    // A second messenger never destroyed: a child of the instance, reported only inside vkDestroyInstance, after the
    // context's own messenger is gone (so only the messenger chained into VkInstanceCreateInfo can see it).
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(ctx->instance(), "vkCreateDebugUtilsMessengerEXT"));
    ASSERT_NE(create, nullptr);
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    mi.pfnUserCallback = [](VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                            const VkDebugUtilsMessengerCallbackDataEXT*, void*) -> VkBool32 { return VK_FALSE; };
    VkDebugUtilsMessengerEXT leaked = VK_NULL_HANDLE;
    ASSERT_EQ(create(ctx->instance(), &mi, nullptr, &leaked), VK_SUCCESS);
    std::shared_ptr<gpu::ValidationLog> log = ctx->validation_log();
    EXPECT_EQ(log->count(), 0u);
    ctx.reset();
    std::vector<std::string> messages = log->messages();
    // VUID-vkDestroyInstance-instance-00629, reported inside vkDestroyInstance.
    EXPECT_EQ(count_containing(messages, "VkDebugUtilsMessengerEXT"), 1u)
        << (messages.empty() ? "no message" : messages[0]);
    EXPECT_EQ(count_containing(messages, "has not been destroyed"), messages.size());
    test::excuse_validation_messages(messages.size());
}

TEST(Validation, SynchronisationValidationReportsAMissingBarrier) {
    std::string why;
    auto sync = validated_context(true, why);
    REQUIRE_CONTEXT(sync, why);
    ASSERT_TRUE(sync->sync_validation_enabled());
    std::shared_ptr<gpu::ValidationLog> log = sync->validation_log();
    // With the barrier: clean, and the right answer.
    EXPECT_EQ(dispatch_then_copy(*sync, true), 3u);
    EXPECT_EQ(log->count(), 0u) << log->messages()[0];
    // Without: the copy reads what the dispatch wrote with no dependency, whatever lavapipe happens to compute.
    dispatch_then_copy(*sync, false);
    sync.reset();
    std::vector<std::string> messages = log->messages();
    EXPECT_EQ(count_containing(messages, "SYNC-HAZARD-READ-AFTER-WRITE"), 1u)
        << (messages.empty() ? "no message" : messages[0]);
    EXPECT_EQ(count_containing(messages, "SYNC-HAZARD"), messages.size());
    test::excuse_validation_messages(messages.size());

    // The same fault under plain validation is not reported: the check above is what synchronisation validation adds.
    auto plain = validated_context(false, why);
    REQUIRE_CONTEXT(plain, why);
    std::shared_ptr<gpu::ValidationLog> plain_log = plain->validation_log();
    dispatch_then_copy(*plain, false);
    plain.reset();
    EXPECT_EQ(plain_log->count(), 0u);
}

TEST(Validation, EnvironmentVariableSelectsTheLayerAndSynchronisationValidation) {
    // What ctest's validation runs rely on (tests/CMakeLists.txt): SNELL_VK_VALIDATION=1 and =sync, and nothing
    // without it. Restored afterwards (a ctest entry runs this test alone in its process).
    const char* was = std::getenv("SNELL_VK_VALIDATION");
    const std::string saved = was ? was : "";
    struct Mode {
        const char* value;
        bool validation, sync;
    };
    for (Mode m : {Mode{"", false, false}, Mode{"1", true, false}, Mode{"sync", true, true}}) {
        setenv("SNELL_VK_VALIDATION", m.value, 1);
        std::string why;
        std::unique_ptr<gpu::Context> ctx;
        try {
            ctx = std::make_unique<gpu::Context>();
        } catch (const Error& e) {
            why = e.what();
        }
        if (was) setenv("SNELL_VK_VALIDATION", saved.c_str(), 1);
        else unsetenv("SNELL_VK_VALIDATION");
        REQUIRE_CONTEXT(ctx, why);
        EXPECT_EQ(ctx->validation_enabled(), m.validation) << "SNELL_VK_VALIDATION=" << m.value;
        EXPECT_EQ(ctx->sync_validation_enabled(), m.sync) << "SNELL_VK_VALIDATION=" << m.value;
    }
}

}  // namespace snell
