// Compile-time proof that the C++ view of every shared struct (shaders/shared/layouts.h) has the std430 layout the
// shaders see: each member is a 16-byte vec4/uvec4, so std430 places member k at byte 16·k and the array stride is
// 16·(member count) with no padding. Generated from layouts.h's member lists (SNELL_SHARED_STRUCTS), so a new
// member or struct is checked with no edit here; tests/parity/layout_probe_test.cpp checks the same on the device.
#include "shared/layouts.h"

#include "core/image.h"
#include "scene/scene.h"
#include "settings/render_settings.h"

#include <cstddef>
#include <initializer_list>
#include <type_traits>

namespace snell::gpu_layout {

static_assert(sizeof(vec4) == 16 && sizeof(uvec4) == 16, "vec4 and uvec4 must be 16 bytes, as in std430");

/// Whether a struct whose member offsets are `offsets` (in order) has std430's layout: member k at byte 16·k and
/// the size 16·(member count), no padding.
template <class S> constexpr bool std430_packed(std::initializer_list<size_t> offsets) {
    size_t k = 0;
    for (size_t o : offsets)
        if (o != 16 * k++) return false;
    return sizeof(S) == 16 * offsets.size() && std::is_standard_layout_v<S> && alignof(S) <= 16;
}

// From the member lists of shared/layouts.h: each member 16 bytes, each struct packed as std430 packs it.
#define SNELL_MEMBER_IS_16_BYTES(S, type, name) \
    static_assert(sizeof(type) == 16, #S "::" #name " must be a 16-byte vec4/uvec4");
#define SNELL_MEMBER_OFFSET(S, type, name) offsetof(S, name),
#define SNELL_CHECK_STD430(S, binding)                              \
    SNELL_MEMBERS_##S(SNELL_MEMBER_IS_16_BYTES) static_assert(      \
        std430_packed<S>({SNELL_MEMBERS_##S(SNELL_MEMBER_OFFSET)}), \
        #S " is not laid out as std430 lays out its members");
SNELL_SHARED_STRUCTS(SNELL_CHECK_STD430)
#define SNELL_COUNT_STRUCT(S, binding) +1
static_assert(0 SNELL_SHARED_STRUCTS(SNELL_COUNT_STRUCT) == SNELL_SHARED_STRUCT_COUNT, "SNELL_SHARED_STRUCT_COUNT");

static_assert(gpu_layout::SNELL_MAX_PANE_CROSSINGS == k_max_pane_crossings, "one pane-crossing cap for both renderers");
static_assert(SNELL_SURFACE_OPAQUE == uint32_t(SurfaceKind::opaque) &&
                  SNELL_SURFACE_BOUNDARY == uint32_t(SurfaceKind::boundary) &&
                  SNELL_SURFACE_PANE == uint32_t(SurfaceKind::pane),
              "the GPU's surface kinds are snell::SurfaceKind's values");
static_assert(SNELL_NO_MEDIUM == k_no_medium, "one 'outside every medium' sentinel for both sides");
static_assert(SNELL_METHOD_WALTER == uint32_t(Method::walter) && SNELL_METHOD_NAIVE == uint32_t(Method::naive) &&
                  SNELL_METHOD_PATHTRACE == uint32_t(Method::pathtrace),
              "the pipeline's method ids are snell::Method's values (SNELL_SPEC_METHOD)");
static_assert(SNELL_VOLUME_SAMPLE == uint32_t(VolumeEstimator::sample) &&
                  SNELL_VOLUME_INTEGRATE == uint32_t(VolumeEstimator::integrate),
              "the pipeline's volume-estimator ids are snell::VolumeEstimator's values");
static_assert(uint32_t(Sampler::independent) == 0 && uint32_t(Sampler::sobol) == 1,
              "SNELL_SPEC_SAMPLER: rng.glsl's sampler_kind 1 is Sobol");
static_assert(gpu_layout::SNELL_LIGHT_POINT == uint32_t(LightType::point) &&
                  gpu_layout::SNELL_LIGHT_DIRECTIONAL == uint32_t(LightType::directional) &&
                  gpu_layout::SNELL_LIGHT_SPOT == uint32_t(LightType::spot),
              "GpuLight kinds are snell::LightType's values");

// Push constants: Vulkan guarantees 128 bytes.
static_assert(sizeof(GpuDispatch) <= 128, "GpuDispatch exceeds the guaranteed push-constant size");
static_assert(sizeof(GpuPresentPush) <= 128, "GpuPresentPush exceeds the guaranteed push-constant size");
static_assert(SNELL_TONEMAP_PBR_NEUTRAL == uint32_t(ToneMapper::pbr_neutral) &&
                  SNELL_TONEMAP_ACES == uint32_t(ToneMapper::aces) &&
                  SNELL_TONEMAP_LINEAR == uint32_t(ToneMapper::linear),
              "the present pass's tone-mapper ids are snell::ToneMapper's values");

#undef SNELL_MEMBER_IS_16_BYTES
#undef SNELL_MEMBER_OFFSET
#undef SNELL_CHECK_STD430
#undef SNELL_COUNT_STRUCT

}  // namespace snell::gpu_layout
