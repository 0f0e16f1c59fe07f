// Parity of the leaf-math twins on the Vulkan device (lavapipe here): optics (Fresnel at a connection and at a
// dielectric, a thin pane's split) and phase (Henyey–Greenstein) against core/optics.h and core/phase.h in f64 on the
// same f32 inputs, and the rng (PCG4D, the unit float, the Sobol stream) bit for bit against core/rng.h. The solver
// twins are in solver_parity_test.cpp; each tolerance is argued as there.
#include "core/image.h"
#include "core/math.h"
#include "core/optics.h"
#include "core/phase.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "gpu/solver_data.h"
#include "tests/parity/parity_harness.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

using gpu_layout::GpuSolverTriangle;
using test::ParityCases;
using test::ParityMode;
using test::round_f32;

double uniform(Rng& rng, double a, double b) { return a + (b - a) * rng.next_double(); }

/// The serial runner (one invocation per workgroup): lavapipe's loop limit then applies to each case alone
/// (solver_types.glsl), and a heavy triangle cannot cut a neighbour's loops short.
test::ParityRunner& runner_with(const std::vector<GpuSolverTriangle>& triangles) {
    test::ParityRunner& r = *test::parity_runner_serial();
    r.set_solver_data({gpu_layout::GpuPnNode{}}, triangles, {gpu_layout::GpuMedium{}});
    return r;
}

}  // namespace

TEST(SolverParity, FresnelAndPhaseMatch) {
    SNELL_PARITY_REQUIRE_VULKAN();
    Rng rng(606, 0, 0);
    Rng pane_rng(607, 0, 0);  // its own stream: the other cases' inputs stay those their tolerances were measured on
    ParityCases cases;
    struct Cpu {
        double t_conn, fr, cos_t, hg;
        PaneSplit<double> pane;
    };
    std::vector<Cpu> cpu;
    const double etas[] = {1.5, 0.75, 2.42, 1.33, 1.0001};
    for (int i = 0; i < 20000; ++i) {
        double eta = round_f32(etas[i % 5]);
        // Connection cosines consistent with Snell, θ_L up to grazing; or, for η < 1, θ_V up to grazing.
        double cos_l = round_f32(uniform(rng, 1e-4, 1)), sin_v = std::sqrt(1 - cos_l * cos_l) / eta;
        if (sin_v >= 1) continue;
        double cos_v = round_f32(std::sqrt(1 - sin_v * sin_v));
        double g = round_f32(uniform(rng, -0.95, 0.95)), cos_s = round_f32(uniform(rng, -1, 1));
        double cos_i = round_f32(uniform(rng, 0, 1)), n_i = round_f32(uniform(rng, 1, 2.5)),
               n_t = round_f32(uniform(rng, 1, 2.5));
        // A thin pane met from either side (cos to its normal of either sign), glass up to diamond's index.
        double pane_cos = round_f32(uniform(pane_rng, -1, 1)), pane_ior = round_f32(uniform(pane_rng, 1, 2.5));
        double pane_t = round_f32(uniform(pane_rng, 0, 1));
        size_t k = cases.add();
        cases.f(k, 0, glm::vec4(float(cos_l), float(cos_v), float(eta), float(g)));
        cases.f(k, 1, glm::vec4(float(cos_i), float(n_i), float(n_t), float(cos_s)));
        cases.f(k, 2, glm::vec4(float(pane_cos), float(pane_ior), float(pane_t), 0.0f));
        Cpu c;
        c.t_conn = fresnel_transmittance_connection(cos_l, cos_v, eta);
        c.fr = fresnel_dielectric(cos_i, n_i, n_t, c.cos_t);
        c.hg = hg_phase(cos_s, g);
        c.pane = pane_split(pane_cos, pane_ior, pane_t);
        cpu.push_back(c);
    }
    test::ParityResults res =
        runner_with({gpu::to_gpu_triangle(test::plane_triangle(false))}).run(ParityMode::optics, cases, 8);
    double e_t = 0, e_fr = 0, e_cos = 0, e_hg = 0, e_pane = 0;
    for (size_t i = 0; i < cpu.size(); ++i) {
        glm::vec4 g = res.f(i, 0);
        e_t = std::max(e_t, std::abs(g.x - cpu[i].t_conn));
        e_fr = std::max(e_fr, std::abs(g.y - cpu[i].fr));
        e_cos = std::max(e_cos, std::abs(g.z - cpu[i].cos_t));
        e_hg = std::max(e_hg, std::abs(g.w - cpu[i].hg) / cpu[i].hg);
        glm::vec4 p = res.f(i, 1);
        const PaneSplit<double>& q = cpu[i].pane;
        e_pane = std::max({e_pane, std::abs(p.x - q.reflect), std::abs(p.y - q.pass), std::abs(p.z - q.diffuse)});
    }
    std::printf("  %zu cases: worst |ΔT| %.2e, |ΔF_r| %.2e, |Δcos_t| %.2e, relative |Δp_HG| %.2e, pane split %.2e\n",
                cpu.size(), e_t, e_fr, e_cos, e_hg, e_pane);
    // Fresnel terms are ratios of O(1) sums: a few ulps of 1 (measured 2e-7) at a connection, whose cosines are
    // inputs. fresnel_dielectric computes cos_t itself, and near TIR F_r has slope ~1/cos_t in it (below).
    EXPECT_LT(e_t, 1e-6);
    EXPECT_LT(e_fr, 1e-4);
    // cos_t = sqrt(1 − sin²) near TIR: the sqrt of a cancelled difference, δ ≈ sqrt(ε) at worst (measured 2e-6).
    EXPECT_LT(e_cos, 1e-3);
    // HG: (1 − g²)/(1 + g² − 2g cos)^{3/2}; the base cancels to (1 − g)² ≈ 2.5e-3 at g = 0.95, cos = 1, which
    // amplifies the ulps of its terms 400× (measured 6e-6).
    EXPECT_LT(e_hg, 1e-4);
    // The pane's split is F_r from air into ior ≥ 1 (never near TIR, unlike F_r above) times factors in [0, 1]; its
    // error grows only with F_r's slope near grazing incidence (measured 3.5e-6 here and 6.2e-6 on another input
    // stream): 3e-5 is five times the worst seen, and far below any pane effect a render test could see.
    EXPECT_LT(e_pane, 3e-5);
}

TEST(SolverParity, Pcg4dAndUnitFloatAreBitExact) {
    SNELL_PARITY_REQUIRE_VULKAN();
    Rng rng(707, 0, 0);
    ParityCases cases;
    std::vector<glm::uvec4> inputs = {glm::uvec4(0u), glm::uvec4(0xffffffffu), glm::uvec4(1u, 2u, 3u, 4u),
                                      glm::uvec4(0x80000000u, 0x7fffffffu, 0xffu, 0xff00u)};
    for (int i = 0; i < 10000; ++i) {
        // Drawn w, z, y, x (GCC's order of the constructor's arguments; C++ leaves it unspecified): every build
        // compares the same inputs.
        uint32_t w = rng.next_u32(), z = rng.next_u32(), y = rng.next_u32(), x = rng.next_u32();
        inputs.push_back(glm::uvec4(x, y, z, w));
    }
    for (const glm::uvec4& v : inputs) cases.u(cases.add(), 0, v);
    test::ParityResults res =
        runner_with({gpu::to_gpu_triangle(test::plane_triangle(false))}).run(ParityMode::rng, cases, 8);
    int mismatches = 0;
    for (size_t i = 0; i < inputs.size(); ++i) {
        glm::uvec4 h = pcg4d(inputs[i]);
        float f = u32_to_unit_float(inputs[i].x);
        uint32_t fb;
        std::memcpy(&fb, &f, 4);
        mismatches += res.u(i, 0) != h || res.u(i, 1).x != fb;
    }
    // Integer arithmetic and an exact conversion: the same bits on every device.
    EXPECT_EQ(mismatches, 0);
}

TEST(SolverParity, SobolStreamIsBitExact) {
    // The Sobol sampler's GLSL twin (shaders/lib/rng.glsl) against core/rng.h: the same 32 bits for random
    // (pixel, sample, seed) and every dimension up to past k_sobol_dimensions (where both fall back to pcg4d),
    // plus the corner keys. Integer arithmetic only: no tolerance.
    SNELL_PARITY_REQUIRE_VULKAN();
    Rng rng(909, 0, 0);
    ParityCases cases;
    std::vector<glm::uvec4> keys = {glm::uvec4(0u), glm::uvec4(0xffffffffu, 0xffffffffu, 0xffffffffu, 63u),
                                    glm::uvec4(1u, 0x80000000u, 7u, 64u)};
    for (int i = 0; i < 20000; ++i) {
        uint32_t w = rng.next_u32() % 70u, z = rng.next_u32(), y = rng.next_u32() % 65536u, x = rng.next_u32() % 4096u;
        keys.push_back(glm::uvec4(x, y, z, w));  // drawn in GCC's order, as above
    }
    for (const glm::uvec4& k : keys) {
        size_t c = cases.add();
        cases.u(c, 1, k);
    }
    test::ParityResults res =
        runner_with({gpu::to_gpu_triangle(test::plane_triangle(false))}).run(ParityMode::rng, cases, 8);
    int mismatches = 0;
    for (size_t i = 0; i < keys.size(); ++i) {
        Rng cpu(keys[i].x, keys[i].y, keys[i].z, Sampler::sobol);
        cpu.dimension = keys[i].w;
        mismatches += res.u(i, 2).x != cpu.next_u32();
    }
    EXPECT_EQ(mismatches, 0);
}

TEST(SamplingParity, FramesCapSamplesAndToneMappersMatch) {
    // Sampling's and tone mapping's leaf twins (shaders/lib/sampling.glsl, tonemap.glsl) against core/math.h,
    // core/sampling.h and core/image.cpp, over random inputs and the corners: normals along ±z with z = ±0 (where
    // orthonormal_basis once chose opposite frames on the two sides), caps from a point to the hemisphere, colours
    // from black to far above white under every mapper and exposure.
    SNELL_PARITY_REQUIRE_VULKAN();
    Rng rng(1010, 0, 0);
    ParityCases cases;
    std::vector<glm::vec3> normals = {{1, 0, 0.0f}, {1, 0, -0.0f},   {0, 1, -0.0f},   {0, 0, 1},
                                      {0, 0, -1},   {0.6f, 0, 0.8f}, {0.6f, 0, -0.8f}};
    for (int i = 0; i < 4000; ++i) {
        const double z = uniform(rng, -1, 1), phi = uniform(rng, 0, 6.283185307179586);
        const double r = std::sqrt(std::max(0.0, 1 - z * z));
        normals.push_back(glm::normalize(glm::vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z))));
    }
    struct Input {
        glm::vec3 n;
        float cos_max, u0, u1;
        glm::vec3 rgb;
        float exposure;
        ToneMapper mapper;
    };
    std::vector<Input> in;
    const ToneMapper mappers[] = {ToneMapper::pbr_neutral, ToneMapper::aces, ToneMapper::linear};
    for (size_t i = 0; i < normals.size(); ++i) {
        Input x{normals[i],
                float(round_f32(uniform(rng, -0.99, 0.9999))),
                float(round_f32(uniform(rng, 0, 1))),
                float(round_f32(uniform(rng, 0, 1))),
                glm::vec3(float(round_f32(uniform(rng, 0, 4))), float(round_f32(uniform(rng, 0, 0.5))),
                          float(round_f32(uniform(rng, 0, 20)))),
                float(round_f32(uniform(rng, -4, 4))),
                mappers[i % 3]};
        size_t c = cases.add();
        cases.f(c, 0, glm::vec4(x.n, 0.0f));
        cases.f(c, 1, glm::vec4(x.cos_max, x.u0, x.u1, 0.0f));
        cases.f(c, 2, glm::vec4(x.rgb, x.exposure));
        cases.u(c, 3, glm::uvec4(uint32_t(x.mapper), 0u, 0u, 0u));
        in.push_back(x);
    }
    test::ParityResults res =
        runner_with({gpu::to_gpu_triangle(test::plane_triangle(false))}).run(ParityMode::sampling, cases, 8);
    double e_frame = 0, e_cap = 0, e_tone = 0;
    for (size_t i = 0; i < in.size(); ++i) {
        const glm::dvec3 n(in[i].n);
        glm::dvec3 t, b;
        orthonormal_basis(n, t, b);
        e_frame = std::max({e_frame, double(glm::length(glm::dvec3(res.f(i, 0)) - t)),
                            double(glm::length(glm::dvec3(res.f(i, 1)) - b))});
        const glm::dvec3 cap = sample_uniform_cap(n, double(in[i].cos_max), double(in[i].u0), double(in[i].u1));
        e_cap = std::max(e_cap, double(glm::length(glm::dvec3(res.f(i, 2)) - cap)));
        const glm::vec3 tone = tone_map(in[i].rgb, in[i].mapper, in[i].exposure);
        e_tone = std::max(e_tone, double(glm::length(glm::vec3(res.f(i, 3)) - tone)));
    }
    std::printf("  %zu cases: worst |Δ frame| %.2e, |Δ cap direction| %.2e, |Δ tone-mapped rgb| %.2e\n", in.size(),
                e_frame, e_cap, e_tone);
    // A frame from a unit normal: sums and products of O(1) terms, a few ulps (a sign chosen differently would be
    // an error of ~2). The cap's direction adds cos/sin of 2π·u1 in f32 (~1e-7 each) and sqrt(1 − z²), whose slope
    // near the pole turns a few ulps of z into ~1e-4 of r: 1e-3 bounds it with room. Tone mapping: rational
    // functions of values up to 2^4·20, clamped to [0, 1]: a few ulps of 1.
    EXPECT_LT(e_frame, 1e-5);
    EXPECT_LT(e_cap, 1e-3);
    EXPECT_LT(e_tone, 1e-5);
}

}  // namespace snell
