// Parity-test machinery (parity_harness.h).
#include "tests/parity/parity_harness.h"

#include "core/error.h"
#include "spirv/parity_solver.h"
#include "spirv/parity_solver_f64.h"
#include "tests/support/validation_check.h"

#include <algorithm>
#include <cstring>
#include <gtest/gtest.h>

namespace snell::test {

using namespace gpu_layout;

namespace {

/// The context and the runner in one static, the runner declared last so it is destroyed first.
struct ContextHolder {
    std::unique_ptr<gpu::Context> ctx;
    std::string why;
    bool tried = false;
    std::unique_ptr<ParityRunner> runner, serial, serial_f32;
};

ContextHolder& holder() {
    static ContextHolder h;
    return h;
}

glm::uvec4 bits(const glm::vec4& v) {
    glm::uvec4 u;
    std::memcpy(&u, &v, sizeof u);
    return u;
}

}  // namespace

gpu::Context* parity_context(std::string* why) {
    ContextHolder& h = holder();
    if (!h.tried) {
        h.tried = true;
        try {
            h.ctx = std::make_unique<gpu::Context>();
        } catch (const Error& e) {
            h.why = e.what();
        }
        // With SNELL_VK_VALIDATION the context runs under VK_LAYER_KHRONOS_validation: it is destroyed (runners
        // first) before the binary's final check (validation_check.h), so leaks reported at vkDestroyDevice count.
        before_validation_check([] {
            ContextHolder& held = holder();
            held.serial_f32.reset(), held.serial.reset(), held.runner.reset(), held.ctx.reset();
        });
    }
    if (why) *why = h.why;
    return h.ctx.get();
}

void ParityCases::f(size_t c, int slot, const glm::vec4& v) { m_words[8 * c + size_t(slot)] = bits(v); }

glm::vec4 ParityResults::f(size_t c, int slot) const {
    glm::uvec4 u = words[stride * c + size_t(slot)];
    glm::vec4 v;
    std::memcpy(&v, &u, sizeof v);
    return v;
}

ParityRunner::ParityRunner(gpu::Context& ctx, uint32_t local_size, bool f64)
    : m_ctx(ctx), m_local_size(local_size), m_f64(f64), m_dummy(ctx, 16), m_nodes(ctx, sizeof(GpuPnNode)),
      m_triangles(ctx, sizeof(GpuSolverTriangle)), m_media(ctx, sizeof(GpuMedium)),
      m_counters(ctx, SNELL_COUNTER_COUNT * sizeof(uint32_t)) {
    // Every solver feature on: the parity shader exercises all code paths.
    std::vector<gpu::SpecConstant> spec = {
        {SNELL_SPEC_SHADING, 1u}, {SNELL_SPEC_FLAT, 1u}, {SNELL_SPEC_INDEX_MATCHED, 1u}, {100u, local_size}};
    if (f64 && !ctx.float64_enabled()) throw Error("parity_solver_f64 needs shaderFloat64, which this device lacks");
    const uint32_t* code = f64 ? spirv::parity_solver_f64.data : spirv::parity_solver.data;
    const size_t words = f64 ? spirv::parity_solver_f64.size : spirv::parity_solver.size;
    m_pipeline = std::make_unique<gpu::ComputePipeline>(ctx, code, words, SNELL_BINDING_COUNT,
                                                        uint32_t(sizeof(glm::uvec4)), spec);
    m_dummy.fill_zero();
    m_counters.fill_zero();
}

void ParityRunner::set_solver_data(const std::vector<GpuPnNode>& nodes, const std::vector<GpuSolverTriangle>& triangles,
                                   const std::vector<GpuMedium>& media) {
    auto upload = [&](gpu::Buffer& b, const void* data, size_t bytes) {
        b = gpu::Buffer(m_ctx, std::max<size_t>(bytes, 16));
        if (bytes) b.upload(data, bytes);
    };
    upload(m_nodes, nodes.data(), nodes.size() * sizeof(GpuPnNode));
    upload(m_triangles, triangles.data(), triangles.size() * sizeof(GpuSolverTriangle));
    upload(m_media, media.data(), media.size() * sizeof(GpuMedium));
}

ParityResults ParityRunner::run(ParityMode mode, const ParityCases& cases, uint32_t stride, uint32_t chunk,
                                bool probe) {
    ParityResults out;
    out.stride = stride;
    const uint32_t n = uint32_t(cases.count());
    out.words.assign(size_t(n) * stride, glm::uvec4(0u));
    if (n == 0) return out;
    gpu::Buffer in(m_ctx, cases.words().size() * sizeof(glm::uvec4));
    in.upload(cases.words());
    gpu::Buffer res(m_ctx, out.words.size() * sizeof(glm::uvec4));
    res.fill_zero();
    // Bindings 0 and 1 are the cases and results; the solver's buffers sit at their shared binding numbers.
    std::vector<const gpu::Buffer*> b(SNELL_BINDING_COUNT, &m_dummy);
    b[0] = &in, b[1] = &res;
    b[SNELL_BINDING_MEDIA] = &m_media, b[SNELL_BINDING_PN_NODES] = &m_nodes;
    b[SNELL_BINDING_SOLVER_TRIANGLES] = &m_triangles, b[SNELL_BINDING_COUNTERS] = &m_counters;
    m_pipeline->bind(b);
    for (uint32_t first = 0; first < n; first += chunk) {
        uint32_t count = std::min(chunk, n - first);
        glm::uvec4 push(uint32_t(mode) | (probe ? 0x100u : 0u), n, stride, first);
        m_ctx.run_commands([&](VkCommandBuffer cb) {
            m_pipeline->record(cb, &push, (count + m_local_size - 1) / m_local_size);
            gpu::compute_barrier(cb);
        });
    }
    res.download(out.words.data(), out.words.size() * sizeof(glm::uvec4));
    return out;
}

std::vector<uint32_t> ParityRunner::counters() {
    std::vector<uint32_t> c(SNELL_COUNTER_COUNT);
    m_counters.download(c.data(), c.size() * sizeof(uint32_t));
    return c;
}

void ParityRunner::reset_counters() { m_counters.fill_zero(); }

ParityRunner* parity_runner() {
    gpu::Context* ctx = parity_context();
    if (!ctx) return nullptr;
    ContextHolder& h = holder();
    if (!h.runner) h.runner = std::make_unique<ParityRunner>(*ctx, 64u, ctx->float64_enabled());
    return h.runner.get();
}

ParityRunner* parity_runner_serial() {
    gpu::Context* ctx = parity_context();
    if (!ctx) return nullptr;
    ContextHolder& h = holder();
    if (!h.serial) h.serial = std::make_unique<ParityRunner>(*ctx, 1u, ctx->float64_enabled());
    return h.serial.get();
}

ParityRunner* parity_runner_serial_f32() {
    gpu::Context* ctx = parity_context();
    if (!ctx) return nullptr;
    ContextHolder& h = holder();
    if (!h.serial_f32) h.serial_f32 = std::make_unique<ParityRunner>(*ctx, 1u, false);
    return h.serial_f32.get();
}

solver::SolverTriangle cpu_triangle(const GpuSolverTriangle& g) {
    solver::SolverTriangle t;
    auto d3 = [](const glm::vec4& v) { return glm::dvec3(glm::vec3(v)); };
    t.p0 = d3(g.p0), t.p1 = d3(g.p1), t.p2 = d3(g.p2);
    t.n0 = d3(g.n0), t.n1 = d3(g.n1), t.n2 = d3(g.n2);
    t.ng = d3(g.ng);
    t.center = d3(g.center_radius);
    t.radius = g.center_radius.w;
    t.cone.axis = d3(g.cone);
    t.cone.angle = g.cone.w;
    t.cone.cos_angle = g.cone_cs.x;
    t.cone.sin_angle = g.cone_cs.y;
    t.flat = (g.info.x & SNELL_TRI_FLAT) != 0;
    t.sliver = (g.info.x & SNELL_TRI_SLIVER) != 0;
    t.owns_edge = uint8_t(g.info.y);
    t.owns_vertex = uint8_t(g.info.z);
    t.scene_triangle = g.info.w;
    return t;
}

}  // namespace snell::test
