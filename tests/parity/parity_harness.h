// Shared machinery of the parity tests (tests/parity): a lavapipe (or any Vulkan) context whose absence skips
// a test only on a machine with no Vulkan at all (never under SNELL_REQUIRE_VULKAN=1:
// tests/support/vulkan_gate.h), the parity_solver.comp pipeline with its buffers, case packing, and
// conversions between the GPU layouts and the C++ solver's records that keep every f32 bit (both twins see
// identical inputs).
#pragma once

#include "gpu/solver_data.h"
#include "gpu/vk_context.h"
#include "gpu/vk_resources.h"
#include "shared/layouts.h"
#include "solver/boundary_mesh.h"
#include "tests/support/vulkan_gate.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

namespace snell::test {

/// The shared Vulkan context of the parity binary, or nullptr with `why` set when Vulkan is unavailable.
gpu::Context* parity_context(std::string* why = nullptr);

/// Ends the calling test when the context could not be made: a skip where this machine has no Vulkan at all
/// and SNELL_REQUIRE_VULKAN is not 1, a failure otherwise (a missing validation layer, a device that does not
/// open).
#define SNELL_PARITY_REQUIRE_VULKAN()                                            \
    do {                                                                         \
        std::string why_;                                                        \
        if (!snell::test::parity_context(&why_)) SNELL_VULKAN_UNAVAILABLE(why_); \
    } while (0)

/// The modes of shaders/parity_solver.comp.
enum class ParityMode : uint32_t {
    cull = 0,
    flat = 1,
    residual = 2,
    gauss_newton = 3,
    solve_triangle = 4,
    effective_distance = 5,
    optics = 6,
    rng = 7,
    connect = 8,
    sampling = 9,  ///< orthonormal_basis, sample_uniform_cap, tone_map
};

/// Cases of 8 uvec4 each (floats stored as bits), the input layout of parity_solver.comp.
class ParityCases {
public:
    size_t add() {
        m_words.resize(m_words.size() + 8, glm::uvec4(0u));
        return count() - 1;
    }
    void f(size_t c, int slot, const glm::vec4& v);
    void u(size_t c, int slot, const glm::uvec4& v) { m_words[8 * c + size_t(slot)] = v; }
    size_t count() const { return m_words.size() / 8; }
    const std::vector<glm::uvec4>& words() const { return m_words; }

private:
    std::vector<glm::uvec4> m_words;
};

/// The results of one run: `stride` uvec4 per case.
struct ParityResults {
    std::vector<glm::uvec4> words;
    uint32_t stride = 0;
    glm::vec4 f(size_t c, int slot) const;
    glm::uvec4 u(size_t c, int slot) const { return words[stride * c + size_t(slot)]; }
};

/// parity_solver.comp with its solver buffers (media, PN nodes, solver triangles, counters).
class ParityRunner {
public:
    /// `local_size` invocations per workgroup (64, or 1: one invocation per lavapipe SIMD group). `f64`: the shader's
    /// f64 root confirmation (parity_solver_f64, as the renderer uses it where the device has shaderFloat64).
    ParityRunner(gpu::Context& ctx, uint32_t local_size, bool f64);
    bool f64() const { return m_f64; }
    /// Uploads the solver arrays (the parity cases refer to triangles by their index in `triangles`).
    void set_solver_data(const std::vector<gpu_layout::GpuPnNode>& nodes,
                         const std::vector<gpu_layout::GpuSolverTriangle>& triangles,
                         const std::vector<gpu_layout::GpuMedium>& media);
    /// Runs every case in dispatches of at most `chunk` invocations (short, so no fence wait nears its timeout).
    /// With `probe`, the last slot of each case receives (g_loop, lavapipe's limit consumed): see parity_solver.comp.
    ParityResults run(ParityMode mode, const ParityCases& cases, uint32_t stride, uint32_t chunk = 4096,
                      bool probe = false);
    /// The counters (SNELL_COUNTER_*) accumulated since the last reset_counters().
    std::vector<uint32_t> counters();
    void reset_counters();

private:
    gpu::Context& m_ctx;
    uint32_t m_local_size;
    bool m_f64;
    std::unique_ptr<gpu::ComputePipeline> m_pipeline;
    gpu::Buffer m_dummy, m_nodes, m_triangles, m_media, m_counters;
};

/// The runners of the parity binary, created on first use (nullptr without Vulkan; a pipeline that does not
/// build throws, which fails the test): 64 invocations per workgroup, and one (`serial`), whose lavapipe loop
/// limit applies to the invocation alone. Both run the shader the renderer runs on this device: with the f64 root
/// confirmation where it has shaderFloat64. `serial_f32` is the f32-only shader (the renderer's without
/// shaderFloat64), serial.
ParityRunner* parity_runner();
ParityRunner* parity_runner_serial();
ParityRunner* parity_runner_serial_f32();

/// The C++ solver's view of a GPU triangle, bit for bit (the f32 values widened to f64).
solver::SolverTriangle cpu_triangle(const gpu_layout::GpuSolverTriangle& g);

/// Rounds to f32 and back, so a value fed to both twins is the same number. Through a volatile: GCC 12.2's SLP
/// vectoriser at -O2 folded the vector round trip glm::dvec3(glm::vec3(v)) to v for some components (seen in this
/// test binary; -fno-tree-slp-vectorize restored the rounding), which fed the C++ twin unrounded inputs.
inline double round_f32(double x) {
    volatile float f = float(x);
    return double(f);
}
inline glm::dvec3 round_f32(const glm::dvec3& v) { return {round_f32(v.x), round_f32(v.y), round_f32(v.z)}; }

}  // namespace snell::test
