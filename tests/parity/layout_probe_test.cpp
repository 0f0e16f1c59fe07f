// Layout layer: the device reads every shared struct (shaders/shared/layouts.h) at the std430 offsets and strides
// that C++ computes (sizeof/offsetof), including the push-constant block. renderer/gpu/gpu_layouts.cpp asserts the
// C++ side at compile time; this test closes the loop on the device (shaders/probe_layout.comp).
#include "gpu/vk_resources.h"
#include "shared/layouts.h"
#include "spirv/probe_layout.h"
#include "tests/parity/parity_harness.h"

#include <cstddef>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace snell {

namespace {

using namespace gpu_layout;

constexpr uint32_t k_base = 0x3f800000u;  // word k of every probe buffer holds k_base + k (1.0f + k ulps: normal)

/// One probed member: its struct's size and its offset; the probe reads element 1, so .x is word
/// (size + offset)/4 and .w three words later.
struct Member {
    const char* name;
    size_t size, offset;
};
#define SNELL_MEMBER(type, member) \
    Member { #type "::" #member, sizeof(type), offsetof(type, member) }

}  // namespace

TEST(LayoutProbe, DeviceSeesTheStd430OffsetsOfCpp) {
    SNELL_PARITY_REQUIRE_VULKAN();
    gpu::Context& ctx = *test::parity_context();
    // The order of shaders/probe_layout.comp: both are generated from layouts.h's member lists.
#define SNELL_PROBED_MEMBER(S, type, name) SNELL_MEMBER(S, name),
#define SNELL_PROBED_STRUCT(S, binding) {SNELL_MEMBERS_##S(SNELL_PROBED_MEMBER)},
    const std::vector<std::vector<Member>> structs = {SNELL_SHARED_STRUCTS(SNELL_PROBED_STRUCT)};
#undef SNELL_PROBED_STRUCT
#undef SNELL_PROBED_MEMBER
    const size_t k_buffers = structs.size();
    ASSERT_EQ(k_buffers, size_t(SNELL_SHARED_STRUCT_COUNT)) << "probe_layout.comp has one buffer per struct";

    // Two elements of each struct, every word numbered.
    std::vector<gpu::Buffer> buffers;
    for (const auto& s : structs) {
        std::vector<uint32_t> words(2 * s[0].size / 4);
        for (size_t k = 0; k < words.size(); ++k) words[k] = k_base + uint32_t(k);
        buffers.emplace_back(ctx, words.size() * 4);
        buffers.back().upload(words);
    }
    gpu::Buffer out(ctx, 4096);
    out.fill_zero();
    std::vector<const gpu::Buffer*> bind;
    for (const gpu::Buffer& b : buffers) bind.push_back(&b);
    bind.push_back(&out);
    gpu::ComputePipeline pipeline(ctx, spirv::probe_layout.data, spirv::probe_layout.size, uint32_t(bind.size()),
                                  uint32_t(sizeof(GpuDispatch)));
    pipeline.bind(bind);
    uint32_t push[sizeof(GpuDispatch) / 4];
    for (uint32_t k = 0; k < sizeof(GpuDispatch) / 4; ++k) push[k] = k_base + k;
    ctx.run_commands([&](VkCommandBuffer cb) {
        pipeline.record(cb, push, 1);
        gpu::compute_barrier(cb);
    });
    std::vector<uint32_t> got(1024);
    out.download(got.data(), got.size() * 4);

    size_t n = 0;
    for (const auto& s : structs)
        for (const Member& m : s) {
            uint32_t x = k_base + uint32_t((m.size + m.offset) / 4);
            EXPECT_EQ(got[n], x) << m.name << ".x: the device reads another word than offsetof + sizeof says";
            EXPECT_EQ(got[n + 1], x + 3) << m.name << ".w";
            n += 2;
        }
    // The push-constant block: work at 0, strata at 16.
    EXPECT_EQ(got[n], k_base + 0) << "push GpuDispatch::work.x";
    EXPECT_EQ(got[n + 1], k_base + 3) << "push GpuDispatch::work.w";
    EXPECT_EQ(got[n + 2], k_base + offsetof(GpuDispatch, strata) / 4) << "push GpuDispatch::strata.x";
    EXPECT_EQ(got[n + 3], k_base + offsetof(GpuDispatch, strata) / 4 + 3) << "push GpuDispatch::strata.w";
    EXPECT_EQ(got[n + 4], 0xffffffffu) << "the probe shader and this test list a different number of members";
}

}  // namespace snell
