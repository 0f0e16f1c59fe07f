// Parity layer for the GLSL solver twins (shaders/lib/solver/*.glsl; the optics, phase and rng twins are in
// optics_rng_parity_test.cpp): each GLSL function runs on the Vulkan device (lavapipe here) over random and hard-case
// inputs (method.md §10) and is compared with its C++ twin in f64 on the SAME inputs (every value rounded to f32
// first, so only the arithmetic differs).
//
// Every tolerance below is the f32 error the computation is expected to carry, with the measured worst case next to
// it (lavapipe, Mesa 22.3.6; the measured values are printed by each test).
#include "core/optics.h"
#include "core/phase.h"
#include "core/rng.h"
#include "gpu/solver_data.h"
#include "solver/cull.h"
#include "solver/effective_distance.h"
#include "solver/triangle_solve.h"
#include "tests/parity/parity_harness.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <gtest/gtest.h>
#include <map>
#include <string>
#include <vector>

namespace snell {

namespace {

using gpu_layout::GpuSolverTriangle;
using test::ParityCases;
using test::ParityMode;
using test::round_f32;

/// One single-triangle configuration as both twins see it.
struct Config {
    solver::SolverTriangle t;  ///< the C++ view of the uploaded GPU triangle (identical f32 values)
    solver::TriangleQuery q;   ///< f32-rounded V, L, η; ε_len of the f32 column (1e-5·S, S = 2)
    std::string kind;
};

constexpr double k_scale = 2.0;                      // S of the unit-size configurations (random_shading_config)
const double k_eps_len = round_f32(1e-5 * k_scale);  // ε_len of the f32 column, given to both twins

double uniform(Rng& rng, double a, double b) { return a + (b - a) * rng.next_double(); }

Config finish(const solver::SolverTriangle& t, const glm::dvec3& v, const glm::dvec3& l, double eta,
              const std::string& kind, std::vector<GpuSolverTriangle>& gpu) {
    Config c;
    gpu.push_back(gpu::to_gpu_triangle(t));
    c.t = test::cpu_triangle(gpu.back());
    c.q = test::make_query(round_f32(v), round_f32(l), round_f32(eta), k_scale);
    c.q.eps_len = k_eps_len;
    c.kind = kind;
    return c;
}

/// Shading-normal configurations: the random set of tests/solver/shading_solver_test.cpp plus the hard cases of
/// method.md §10 that concern one triangle (η < 1, diamond, η near 1, V close to the surface, grazing light).
std::vector<Config> shading_configs(int per_kind, std::vector<GpuSolverTriangle>& gpu) {
    Rng rng(101, 0, 0);
    std::vector<Config> out;
    struct Kind {
        const char* name;
        double eta, s_lo, s_hi, depth_lo, depth_hi;
        bool grazing;
    };
    const Kind kinds[] = {
        {"random", 1.5, 0.1, 1.0, 0.05, 3.0, false},    {"bubble", 0.75, 0.1, 1.0, 0.05, 3.0, false},
        {"diamond", 2.42, 0.1, 1.0, 0.05, 3.0, false},  {"eta_near_one", 1.01, 0.1, 0.5, 0.05, 3.0, false},
        {"v_close", 1.5, 0.1, 1.0, 0.002, 0.05, false}, {"mild", 1.5, 0.01, 0.15, 0.05, 3.0, false},
        {"grazing", 1.5, 0.05, 0.3, 0.05, 3.0, true},
    };
    for (const Kind& k : kinds)
        for (int i = 0; i < per_kind; ++i) {
            test::ShadingConfig s = test::random_shading_config(rng, k.eta, k.s_lo, k.s_hi, k.depth_lo, k.depth_hi);
            glm::dvec3 l = s.q.l;
            if (k.grazing) {  // the light 80°–89.5° from the facet normal: θ_L → 90°, θ_V → θ_c
                glm::dvec3 target = 0.5 * (s.t.p0 + s.t.p1);
                double th = uniform(rng, 80.0, 89.5) * k_pi / 180, ph = uniform(rng, 0, 2 * k_pi),
                       d = uniform(rng, 1, 10);
                l = target + d * glm::dvec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
            }
            out.push_back(finish(s.t, s.q.v, l, k.eta, k.name, gpu));
        }
    return out;
}

/// Flat configurations: random heights and offsets, plus normal incidence, V on or just above the plane, L on the
/// plane, grazing exit, η < 1 and diamond.
std::vector<Config> flat_configs(int per_kind, std::vector<GpuSolverTriangle>& gpu) {
    Rng rng(202, 0, 0);
    std::vector<Config> out;
    const char* kinds[] = {"random",     "bubble",  "diamond", "normal_incidence", "v_on_plane", "v_above",
                           "l_on_plane", "grazing", "far"};
    for (const char* kind : kinds)
        for (int i = 0; i < per_kind; ++i) {
            std::string k = kind;
            // Draws sequenced in GCC's order (right to left; C++ leaves a call's argument order unspecified and clang
            // goes left to right), so that every build compares the same cases.
            auto xy = [&](double x_lo, double x_hi, double y_lo, double y_hi, double z) {
                double y = uniform(rng, y_lo, y_hi), x = uniform(rng, x_lo, x_hi);
                return glm::dvec3(x, y, z);
            };
            glm::dvec3 p0 = xy(-3, -1, -3, -1, 0), p1 = xy(1, 3, -3, -1, 0), p2 = xy(-1, 1, 1, 3, 0);
            // Tilt the plane so that N_g is not an axis (f32 rounding of every coordinate matters).
            glm::dvec3 axis = glm::normalize(xy(-1, 1, -1, 1, 3.0));
            auto tilt = [&](const glm::dvec3& p) {
                glm::dvec3 z(0, 0, 1), x = glm::normalize(glm::cross(axis, glm::dvec3(0, 1, 0))),
                                       y = glm::cross(axis, x);
                return glm::dvec3(5, -2, 1) + p.x * x + p.y * y + p.z * axis + 0.0 * z;
            };
            solver::SolverTriangle t = test::make_triangle(tilt(p0), tilt(p1), tilt(p2));
            double eta = k == "bubble" ? 0.75 : k == "diamond" ? 2.42 : 1.5;
            glm::dvec3 foot = tilt(xy(-1, 1, -1, 1, 0));
            double h_v = std::exp(uniform(rng, std::log(0.01), std::log(3.0)));
            double h_l = std::exp(uniform(rng, std::log(0.01), std::log(10.0)));
            glm::dvec3 side = glm::normalize(glm::cross(t.ng, glm::dvec3(uniform(rng, -1, 1), 1, 0.3)));
            glm::dvec3 off = uniform(rng, 0, 10) * side;
            glm::dvec3 v = foot - h_v * t.ng, l = foot + off + h_l * t.ng;
            if (k == "normal_incidence") l = foot + h_l * t.ng;
            if (k == "v_on_plane") v = foot + uniform(rng, -0.5, 0.5) * k_eps_len * t.ng;
            if (k == "v_above") v = foot + uniform(rng, 2, 100) * k_eps_len * t.ng;
            if (k == "l_on_plane") l = foot + off + uniform(rng, -0.5, 0.5) * k_eps_len * t.ng;
            if (k == "grazing") l = foot + off * 10.0 + 1e-3 * t.ng;
            if (k == "far") l = foot + 100.0 * off + 200.0 * t.ng;
            out.push_back(finish(t, v, l, eta, kind, gpu));
        }
    return out;
}

glm::vec4 f4(const glm::dvec3& v, double w) { return glm::vec4(glm::vec3(v), float(w)); }
glm::dvec3 d3(const glm::vec4& v) { return glm::dvec3(glm::vec3(v)); }
float from_bits(uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

/// Fills slots 0 and 1 with (V, η) and (L, ε_len), the query layout of parity_solver.comp.
void put_query(ParityCases& cases, size_t c, const solver::TriangleQuery& q) {
    cases.f(c, 0, f4(q.v, q.eta));
    cases.f(c, 1, f4(q.l, q.eps_len));
}

/// One case per configuration: its query, and in word 2 the index of its triangle in the solver data.
ParityCases triangle_cases(const std::vector<Config>& configs) {
    ParityCases cases;
    for (size_t i = 0; i < configs.size(); ++i) {
        size_t c = cases.add();
        put_query(cases, c, configs[i].q);
        cases.u(c, 2, glm::uvec4(uint32_t(i), 0, 0, 0));
    }
    return cases;
}

/// The serial runner (one invocation per workgroup): lavapipe's loop limit then applies to each case alone
/// (solver_types.glsl), and a heavy triangle cannot cut a neighbour's loops short.
test::ParityRunner& runner_with(const std::vector<GpuSolverTriangle>& triangles) {
    test::ParityRunner& r = *test::parity_runner_serial();
    r.set_solver_data({gpu_layout::GpuPnNode{}}, triangles, {gpu_layout::GpuMedium{}});
    return r;
}

}  // namespace

namespace {

/// The cull tests of cull.glsl against cull.h on random spheres, cones, receivers and lights: light points, or with
/// `at_infinity` unit directions ω_L towards lights at infinity (θ_L = 0, the spindle a cone from V).
void cull_parity(bool at_infinity) {
    std::vector<GpuSolverTriangle> gpu;
    std::vector<Config> tris = shading_configs(20, gpu);
    Rng rng(303, 0, 0);
    const double etas[] = {1.5, 0.75, 2.42, 1.0001, 1.33};
    struct Cpu {
        uint32_t bits;
        double margin_plane, margin_contains;
        solver::SphereView s;
        solver::CullFrame f;
    };
    ParityCases cases;
    std::vector<Cpu> cpu;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        auto unit = [&]() {
            double z = uniform(rng, -1, 1), ph = uniform(rng, 0, 2 * k_pi), r = std::sqrt(1 - z * z);
            return glm::dvec3(r * std::cos(ph), r * std::sin(ph), z);
        };
        double cz = uniform(rng, -10, 10), cy = uniform(rng, -10, 10), cx = uniform(rng, -10, 10);  // GCC's order
        glm::dvec3 c = round_f32(glm::dvec3(cx, cy, cz));
        // Radii from tiny (θ ~ 1e-5: the f32 cancellation case of half_angle_sin) to larger than the distances.
        double r = round_f32(std::exp(uniform(rng, std::log(1e-4), std::log(8.0))));
        glm::dvec3 v = round_f32(c + std::exp(uniform(rng, std::log(1e-3), std::log(20.0))) * unit());
        glm::dvec3 l = round_f32(c + std::exp(uniform(rng, std::log(0.1), std::log(200.0))) * unit());
        if (at_infinity) l = round_f32(unit());
        double eta = round_f32(etas[i % 5]);
        solver::NormalCone cone;
        double phi = i % 7 == 0 ? k_pi : i % 7 == 1 ? 0.0 : std::exp(uniform(rng, std::log(1e-5), std::log(2.0)));
        cone.axis = round_f32(unit());
        cone.angle = round_f32(phi);
        cone.cos_angle = round_f32(std::cos(phi));
        cone.sin_angle = round_f32(std::sin(phi));
        uint32_t tri = uint32_t(i) % uint32_t(tris.size());
        size_t k = cases.add();
        cases.f(k, 0, f4(v, eta));
        cases.f(k, 1, f4(l, 0));
        cases.f(k, 2, f4(c, r));
        cases.f(k, 3, f4(cone.axis, cone.angle));
        cases.f(k, 4, glm::vec4(float(cone.cos_angle), float(cone.sin_angle), from_bits(tri), 0.0f));
        cases.u(k, 7, glm::uvec4(at_infinity ? 1u : 0u, 0u, 0u, 0u));
        Cpu x;
        x.f = solver::make_cull_frame(v, l, eta, at_infinity);
        x.s = solver::view_sphere(x.f, c, r);
        const solver::SolverTriangle& t = tris[tri].t;
        x.bits = (solver::cull_cone_sidedness(x.s, cone) ? 1u : 0u) |
                 (solver::cull_critical_angle(x.f, x.s, cone) ? 2u : 0u) |
                 (solver::cull_spindle_node(x.f, x.s, c, r) ? 4u : 0u) |
                 (solver::cull_spindle_exact(x.f, c, r) ? 8u : 0u) |
                 (solver::cull_half_vector_cone(x.f, x.s, cone) ? 16u : 0u) |
                 (solver::cull_plane_sidedness(x.f, t) ? 32u : 0u) | (x.s.contains ? 64u : 0u);
        x.margin_plane =
            std::min(std::abs(glm::dot(at_infinity ? l : l - t.p0, t.ng)), std::abs(glm::dot(v - t.p0, t.ng)));
        x.margin_contains =
            std::min(std::abs(glm::length(v - c) - r), at_infinity ? 1e300 : std::abs(glm::length(l - c) - r));
        cpu.push_back(x);
    }
    test::ParityResults res = runner_with(gpu).run(ParityMode::cull, cases, 8);
    const char* names[] = {"cone sidedness", "critical angle", "spindle (node)", "spindle (exact)", "half-vector cone"};
    int gpu_only[5] = {0}, cpu_only[5] = {0}, culled[5] = {0}, plane_mismatch = 0, contains_mismatch = 0;
    double view_err = 0, frame_err = 0, view_under = 0;
    for (int i = 0; i < n; ++i) {
        uint32_t g = res.u(size_t(i), 0).x, c = cpu[size_t(i)].bits;
        for (int b = 0; b < 5; ++b) {
            bool gb = (g >> b) & 1u, cb = (c >> b) & 1u;
            culled[b] += cb;
            gpu_only[b] += gb && !cb;
            cpu_only[b] += cb && !gb;
        }
        // Exact tests (no slack) may differ only where V or L is within f32 rounding of the plane / sphere.
        if (((g ^ c) & 32u) && cpu[size_t(i)].margin_plane > 1e-5) ++plane_mismatch;
        if (((g ^ c) & 64u) && cpu[size_t(i)].margin_contains > 1e-5) ++contains_mismatch;
        if (!cpu[size_t(i)].s.contains && !(g & 64u)) {
            glm::vec4 s = res.f(size_t(i), 1);
            const solver::SphereView& x = cpu[size_t(i)].s;
            // Compare the angles θ_V, θ_L. A rounding δ of the sine moves θ by δ/cos θ (≈ sqrt(δ) at tangency), so
            // the error is measured as |Δθ|·cos θ; the f32 view must also never be the smaller angle.
            double tv = std::atan2(x.sin_v, x.cos_v), tl = std::atan2(x.sin_l, x.cos_l);
            double gv = std::atan2(double(s.x), double(s.y)), gl = std::atan2(double(s.z), double(s.w));
            view_err = std::max({view_err, std::abs(gv - tv) * x.cos_v, std::abs(gl - tl) * x.cos_l});
            view_under = std::max({view_under, tv - gv, tl - gl});
        }
        if (at_infinity) continue;  // no segment V–L: the spindle's ρ_max, R, c are unused (∞ in f64, finite in f32)
        glm::vec4 fr = res.f(size_t(i), 2);
        const solver::CullFrame& f = cpu[size_t(i)].f;
        frame_err = std::max({frame_err, std::abs(fr.x - f.rho_max) / f.ell, std::abs(fr.w - f.ell) / f.ell,
                              std::abs(fr.y - f.spindle_r) / f.spindle_r, std::abs(fr.z - f.spindle_c) / f.spindle_r});
    }
    for (int b = 0; b < 5; ++b) {
        std::printf("  %-16s culled by f64 %5d / %d, f32 only %d, f64 only %d\n", names[b], culled[b], n, gpu_only[b],
                    cpu_only[b]);
        // The GPU's slack ε_ang = 1e-5 is 1e4 times the CPU's and covers f32 rounding: it never culls what f64 keeps.
        EXPECT_EQ(gpu_only[b], 0) << names[b] << " culled in f32 what the f64 reference keeps (non-conservative)";
        // The larger slack keeps only what lies within ε_ang of a threshold (1e-5 in cosine, 1e-5·ℓ in distance for
        // the spindles, which with ℓ up to 200 and radii down to 1e-4 holds 0.5% of these draws): at most 2%.
        EXPECT_LE(cpu_only[b], n / 50) << names[b];
    }
    std::printf("  sphere view max |Δθ|·cos θ %.2e (largest under-estimate %.2e rad), frame max rel |Δ| %.2e\n",
                view_err, view_under, frame_err);
    EXPECT_EQ(plane_mismatch, 0) << "plane sidedness differs away from the plane";
    EXPECT_EQ(contains_mismatch, 0) << "sphere containment differs away from the sphere";
    // θ_V, θ_L: the sine carries ~2 ulps and is rounded up by 4 (view_sphere), so |Δθ|·cos θ ≲ 6ε ≈ 7e-7.
    EXPECT_LT(view_err, 1e-6);
    // Never smaller than the f64 angle beyond the f64 reference's own rounding: the f32 view is conservative.
    EXPECT_LT(view_under, 1e-12);
    // ρ_max, R, c relative to ℓ and R: f32 sqrt and division, and the trig-free ρ_max against tan(acos κ / 2) in f64
    // (measured ~1e-7).
    EXPECT_LT(frame_err, 1e-5);
}

}  // namespace

TEST(SolverParity, CullTestsAgreeAndNeverCullWhatTheReferenceKeeps) {
    SNELL_PARITY_REQUIRE_VULKAN();
    cull_parity(false);
}

TEST(SolverParity, CullTestsAgreeForALightAtInfinity) {
    SNELL_PARITY_REQUIRE_VULKAN();
    cull_parity(true);
}

TEST(SolverParity, FlatPlaneSolveMatches) {
    SNELL_PARITY_REQUIRE_VULKAN();
    std::vector<GpuSolverTriangle> gpu;
    std::vector<Config> configs = flat_configs(400, gpu);
    ParityCases cases = triangle_cases(configs);
    test::ParityResults res = runner_with(gpu).run(ParityMode::flat, cases, 8);
    int ok_mismatch = 0, solved = 0;
    double worst = 0;
    uint32_t max_iter = 0;
    std::string worst_kind;
    for (size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        glm::dvec3 p;
        uint32_t it = 0;
        bool ok = solver::solve_flat_plane(c.t, c.q, p, it);
        glm::vec4 g = res.f(i, 0);
        bool gok = g.w != 0;
        max_iter = std::max(max_iter, res.u(i, 1).x);
        if (ok != gok) {
            // Only where L or V lies within the f32 rounding of the plane does the accept decision differ.
            double h_l = glm::dot(c.q.l - c.t.p0, c.t.ng), h_v = -glm::dot(c.q.v - c.t.p0, c.t.ng);
            bool near = std::abs(h_l - c.q.eps_len) < 1e-5 || std::abs(h_v + c.q.eps_len) < 1e-5;
            ok_mismatch += !near;
            continue;
        }
        if (!ok) continue;
        ++solved;
        // Both twins stop at |f| < τ_1D (f32: 1e-6), so x* is known to δx = τ_1D/f'(x*) only: f' = η h_V²/a^{3/2} +
        // h_L²/b^{3/2} is tiny where both legs graze (1e-6 at h = 0.01, x = 5). Add the f32 rounding of P (the feet
        // and x are formed relative to P0, |P| ≲ 20: 1e-6·(|P| + d)). The error in those units must stay below 2: the
        // two stopping errors (f32 and f64) plus f32's noise in f (~5e-7, below τ_1D).
        glm::dvec3 v = solver::effective_receiver(c.t, c.q.v, c.q.eps_len);
        double h_v = -glm::dot(v - c.t.p0, c.t.ng), h_l = glm::dot(c.q.l - c.t.p0, c.t.ng);
        glm::dvec3 vf = v + h_v * c.t.ng, lf = c.q.l - h_l * c.t.ng;
        double d = glm::length(lf - vf), x = glm::length(p - vf);
        double a = x * x + h_v * h_v, b = (d - x) * (d - x) + h_l * h_l;
        double fp = c.q.eta * h_v * h_v / (a * std::sqrt(a)) + h_l * h_l / (b * std::sqrt(b));
        double allowed = 1e-6 / fp + 1e-6 * (glm::length(p) + d);
        // Every case is compared: the f64 twin never returns an unconverged root (solve_flat_plane bisects past
        // K_1D; tests/solver/flat_solver_test.cpp covers the grazing exits that used to end there short of it).
        double err = glm::length(d3(g) - p) / allowed;
        if (err > worst) worst = err, worst_kind = c.kind;
    }
    std::printf("  %zu configurations, %d solved; accept mismatches %d; worst |Δp| %.2f of its bound (%s); max "
                "iterations %u\n",
                configs.size(), solved, ok_mismatch, worst, worst_kind.c_str(), max_iter);
    EXPECT_EQ(ok_mismatch, 0);
    EXPECT_LT(worst, 2.0);
    EXPECT_LE(max_iter, 16u);  // K_1D
}

TEST(SolverParity, ResidualAndJacobianMatch) {
    SNELL_PARITY_REQUIRE_VULKAN();
    std::vector<GpuSolverTriangle> gpu;
    std::vector<Config> configs = shading_configs(300, gpu);
    Rng rng(404, 0, 0);
    ParityCases cases;
    std::vector<glm::dvec2> uvs;
    for (size_t i = 0; i < configs.size(); ++i) {
        double v = round_f32(uniform(rng, -0.3, 1.2)), u = round_f32(uniform(rng, -0.3, 1.2));  // GCC's order
        glm::dvec2 uv(u, v);
        uvs.push_back(uv);
        size_t c = cases.add();
        put_query(cases, c, configs[i].q);
        cases.f(c, 2, glm::vec4(float(uv.x), float(uv.y), from_bits(uint32_t(i)), 0.0f));
    }
    test::ParityResults res = runner_with(gpu).run(ParityMode::residual, cases, 8);
    int valid_mismatch = 0;
    double worst_f = 0, worst_j = 0, worst_p = 0;
    for (size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        solver::Residual r = solver::evaluate_residual(c.t, c.q, uvs[i]);
        bool gvalid = res.f(i, 0).w != 0;
        if (r.valid != gvalid) {
            ++valid_mismatch;
            continue;
        }
        if (!r.valid) continue;
        glm::dvec3 du, dv;
        solver::residual_jacobian(c.t, c.q, r, du, dv);
        // F's f32 noise: the normalisations (~ε(η + 1)/|h̃|) plus |P − P0|·ε(η/d_V + 1/d_L)/|h̃| (residual_tolerance's
        // floor without its factor 16), so scale the error by that floor.
        double floor = 1.2e-7 * (2.0 * (c.q.eta / r.d_v + 1 / r.d_l) + c.q.eta + 1) / r.h_len;
        worst_f = std::max(worst_f, glm::length(d3(res.f(i, 0)) - r.f) / floor);
        // J's entries scale like η/(d_V|h̃|) + 1/|Ñ|; relative error a few ε over that magnitude.
        double jscale = glm::length(du) + glm::length(dv) + 1;
        worst_j = std::max(worst_j, (glm::length(d3(res.f(i, 1)) - du) + glm::length(d3(res.f(i, 2)) - dv)) / jscale);
        worst_p = std::max(worst_p, glm::length(d3(res.f(i, 3)) - r.p));
    }
    std::printf("  %zu evaluations: valid mismatches %d; worst |ΔF|/floor %.2f, |ΔJ|/|J| %.2e, |ΔP| %.2e\n",
                configs.size(), valid_mismatch, worst_f, worst_j, worst_p);
    EXPECT_EQ(valid_mismatch, 0);
    // Within 16 times the per-evaluation rounding floor: the factor residual_tolerance uses (measured 0.8).
    EXPECT_LT(worst_f, 16.0);
    // J loses the leading digits of the projector differences: measured 2e-6 relative; 1e-4 allows V at depth 0.002.
    EXPECT_LT(worst_j, 1e-4);
    // P = P0 + u e1 + v e2 with |P| ≲ 2: a few f32 ulps (measured 2e-7).
    EXPECT_LT(worst_p, 1e-6);
}

TEST(SolverParity, GaussNewtonConvergesToTheSameRoots) {
    SNELL_PARITY_REQUIRE_VULKAN();
    std::vector<GpuSolverTriangle> gpu;
    std::vector<Config> configs = shading_configs(300, gpu);
    ParityCases cases;
    std::vector<glm::dvec2> seeds;
    for (size_t i = 0; i < configs.size(); ++i) {
        glm::dvec2 seed = solver::straight_line_seed(configs[i].t, configs[i].q);
        seed = glm::dvec2(round_f32(seed.x), round_f32(seed.y));
        seeds.push_back(seed);
        size_t c = cases.add();
        put_query(cases, c, configs[i].q);
        cases.f(c, 2, glm::vec4(float(seed.x), float(seed.y), from_bits(uint32_t(i)), 1.0f));
    }
    test::ParityResults res = runner_with(gpu).run(ParityMode::gauss_newton, cases, 8);
    int both = 0, ok_mismatch = 0, accept_mismatch = 0, verdict_mismatch = 0;
    double worst = 0, worst_seed = 0;
    for (size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        solver::SolverStats stats;
        glm::dvec2 uv = seeds[i];
        bool ok = solver::gauss_newton(c.t, c.q, uv, 1.0, stats);
        bool accepted = ok && solver::accept_root(c.t, c.q, uv, stats);
        glm::vec4 g = res.f(i, 0), g1 = res.f(i, 1);
        bool gok = g.z != 0, gacc = g.w != 0;
        // Only results that the triangle could accept matter: roots far outside belong to neighbours, and there the
        // looser f32 τ_F converges before the "far outside after 3 steps" exit that ends the f64 run (§4.4).
        auto near = [](double u, double v) { return u > -0.1 && v > -0.1 && u + v < 1.1; };
        bool relevant = (ok && near(uv.x, uv.y)) || (gok && near(g.x, g.y));
        ok_mismatch += relevant && ok != gok;
        accept_mismatch += relevant && ok && gok && accepted != gacc;
        worst_seed = std::max(worst_seed, glm::length(glm::dvec2(g1.y, g1.z) - solver::straight_line_seed(c.t, c.q)));
        solver::HeuristicVerdict v = solver::heuristic_verdict(c.t, c.q, solver::SubTriangle{}, 0.25, 4);
        verdict_mismatch += uint32_t(v) != res.u(i, 2).x;
        if (!(ok && gok && accepted && gacc)) continue;
        ++both;
        // |F| < τ pins (u, v) to δ ≈ |F|/σ_min(J) (Gauss–Newton's linearisation); the f32 root carries its final |F|
        // (≤ residual_tolerance ~1e-5; its rounding noise ~1e-6 where it is smaller) and the f64 one ~1e-14, and (u, v)
        // itself is rounded to ~1e-7·(1 + |uv|). The gap, in units of that bound, must stay below 2.
        solver::Residual r = solver::evaluate_residual(c.t, c.q, uv);
        glm::dvec3 ju, jv;
        solver::residual_jacobian(c.t, c.q, r, ju, jv);
        double a = glm::dot(ju, ju), b = glm::dot(ju, jv), cc = glm::dot(jv, jv);
        double sigma_min = std::sqrt(0.5 * (a + cc) - std::sqrt(0.25 * (a - cc) * (a - cc) + b * b));
        double bound = std::max(double(g1.x), 1e-6) / sigma_min + 1e-6 * (1 + glm::length(uv));
        double err = glm::length(glm::dvec2(g.x, g.y) - uv) / bound;
        worst = std::max(worst, err);
    }
    const size_t n = configs.size();
    std::printf("  %zu runs, %d converged and accepted on both; convergence mismatches %d, acceptance mismatches %d, "
                "whole-triangle verdict mismatches %d; worst |Δuv| %.2f of its bound; worst seed |Δuv| %.2e\n",
                n, both, ok_mismatch, accept_mismatch, verdict_mismatch, worst, worst_seed);
    // Convergence differs only where one precision stalls at its floor (V close, grazing): at most 1%.
    EXPECT_LE(ok_mismatch, int(n / 100));
    EXPECT_LE(accept_mismatch, int(n / 100));
    // The oracle's thresholds see f32-perturbed solid angles: at most 2% of verdicts may flip.
    EXPECT_LE(verdict_mismatch, int(n / 50));
    EXPECT_LT(worst, 2.0);
    // The seed: a segment–plane intersection with |V|, |L| ≲ 10 in f32 (a few ulps of 10 over the triangle size 1).
    EXPECT_LT(worst_seed, 1e-5);
}

TEST(SolverParity, SolveTriangleFindsTheSameRoots) {
    SNELL_PARITY_REQUIRE_VULKAN();
    std::vector<GpuSolverTriangle> gpu;
    std::vector<Config> configs = shading_configs(400, gpu);
    ParityCases cases = triangle_cases(configs);
    test::ParityRunner& runner = runner_with(gpu);
    ParityCases none;
    none.u(none.add(), 0, glm::uvec4(0u));
    const uint32_t base = runner.run(ParityMode::rng, none, 8, 4096, true).u(0, 7).y;  // the harness's own loops
    test::ParityResults res = runner.run(ParityMode::solve_triangle, cases, 8, 4096, true);
    struct Tally {
        int configs = 0, roots = 0, agree = 0, edge = 0;
    };
    std::map<std::string, Tally> by_kind;
    double worst = 0;
    uint32_t max_loop = 0, max_consumed = 0;
    int accounting_violations = 0;
    for (size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        max_consumed = std::max(max_consumed, res.u(i, 7).y);
        accounting_violations += res.u(i, 7).y > res.u(i, 7).x + base;
        std::vector<solver::Root> roots;
        solver::SolverStats stats;
        solver::solve_triangle(c.t, c.q, solver::SolverOptions{}, roots, stats);
        uint32_t n = res.u(i, 0).x;
        max_loop = std::max(max_loop, res.u(i, 0).y);

        std::vector<glm::dvec3> g;
        for (uint32_t k = 0; k < std::min(n, 6u); ++k) g.push_back(d3(res.f(i, 1 + int(k))));
        Tally& t = by_kind[c.kind];
        ++t.configs;
        t.roots += int(roots.size());
        // Same count, and each f64 root has an f32 root within 1e-4 (GN leaves |F| ≲ 1e-5 and σ_min ≳ 0.1 here).
        bool same = g.size() == roots.size();
        for (const solver::Root& r : roots) {
            double best = 1e30;
            for (const glm::dvec3& p : g) best = std::min(best, glm::length(p - r.p));
            same = same && best < 1e-4;
            if (best < 1e-4) worst = std::max(worst, best);
        }
        if (same) {
            ++t.agree;
            continue;
        }
        // The explained exception: a root within the f32 edge band β = max(ε_len, 1e-4·d_V) of the triangle's
        // border, which the f32 inside test accepts (all edges owned) and the f64 one (β = 1e-9·d_V) may not.
        auto near_edge = [&](const glm::dvec3& p) {
            glm::dvec2 uv = solver::barycentrics(c.t, p);
            double w[3] = {1 - uv.x - uv.y, uv.x, uv.y};
            double beta = std::max(c.q.eps_len, 1e-4 * glm::length(c.q.v - p));
            return *std::min_element(w, w + 3) * 1.0 < 2 * beta;  // unit-size triangles: barycentric ≈ distance
        };
        bool explained = false;
        for (const glm::dvec3& p : g) explained |= near_edge(p);
        for (const solver::Root& r : roots) explained |= near_edge(r.p);
        t.edge += explained;
        if (!explained)
            std::printf("  unexplained (%s): f64 %zu roots, f32 %u; V (%g %g %g) L (%g %g %g)\n", c.kind.c_str(),
                        roots.size(), n, c.q.v.x, c.q.v.y, c.q.v.z, c.q.l.x, c.q.l.y, c.q.l.z);
    }
    int configs_total = 0, agree = 0, explained = 0;
    for (const auto& [kind, t] : by_kind) {
        std::printf("  %-13s %4d configurations, %4d f64 roots, agree %4d, edge-band exceptions %d\n", kind.c_str(),
                    t.configs, t.roots, t.agree, t.edge);
        configs_total += t.configs, agree += t.agree, explained += t.edge;
    }
    std::printf(
        "  worst matched |Δp| %.2e; largest g_loop of one solve %u, largest measured share of lavapipe's limit %u "
        "(harness %u)\n",
        worst, max_loop, max_consumed, base);
    EXPECT_GE(agree, int(0.99 * configs_total)) << "root sets differ on more than 1% of triangles";
    EXPECT_EQ(agree + explained, configs_total) << "unexplained root-set differences";
    EXPECT_LT(max_loop, gpu_layout::SNELL_LOOP_BUDGET);
    // g_loop plus the harness's own masked loops bounds lavapipe's real count (solver_types.glsl's accounting).
    EXPECT_EQ(accounting_violations, 0);
}

TEST(SolverParity, EffectiveDistancesMatch) {
    SNELL_PARITY_REQUIRE_VULKAN();
    std::vector<GpuSolverTriangle> gpu;
    std::vector<Config> configs = shading_configs(200, gpu);
    Rng rng(505, 0, 0);
    ParityCases cases;
    struct Cpu {
        double flat, ray;
    };
    std::vector<Cpu> cpu;
    for (size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        std::vector<solver::Root> roots;
        solver::SolverStats stats;
        solver::solve_triangle(c.t, c.q, solver::SolverOptions{}, roots, stats);
        if (roots.empty()) continue;
        // The ray differential at a root (inputs rounded to f32); the flat closed form on random legs and cosines.
        glm::dvec3 p = round_f32(roots[0].p);
        double d_v = round_f32(glm::length(c.q.v - p)), d_l = round_f32(glm::length(c.q.l - p));
        glm::dvec3 w_v = round_f32((c.q.v - p) / glm::length(c.q.v - p)),
                   w_l = round_f32((c.q.l - p) / glm::length(c.q.l - p));
        double fd_v = round_f32(uniform(rng, 0.01, 10)), fd_l = round_f32(uniform(rng, 0.01, 100));
        double cos_l = round_f32(uniform(rng, 0.01, 1)), eta = c.q.eta;
        double sin_v = std::sqrt(1 - cos_l * cos_l) / eta;
        double cos_v = round_f32(sin_v < 1 ? std::sqrt(1 - sin_v * sin_v) : 0.5);
        size_t k = cases.add();
        cases.f(k, 0, glm::vec4(float(fd_v), float(fd_l), float(cos_l), float(cos_v)));
        cases.f(k, 1, glm::vec4(float(eta), from_bits(uint32_t(i)), float(d_v), float(d_l)));
        cases.f(k, 2, f4(p, 0));
        cases.f(k, 3, f4(w_v, 0));
        cases.f(k, 4, f4(w_l, 0));
        cpu.push_back({solver::effective_distance_flat(fd_v, fd_l, cos_l, cos_v, eta),
                       solver::effective_distance_ray_differential(c.t, p, w_v, w_l, d_v, d_l, eta)});
    }
    test::ParityResults res = runner_with(gpu).run(ParityMode::effective_distance, cases, 8);
    double worst_flat = 0, worst_ray = 0;
    for (size_t i = 0; i < cpu.size(); ++i) {
        glm::vec4 g = res.f(i, 0);
        worst_flat = std::max(worst_flat, std::abs(g.x - cpu[i].flat) / cpu[i].flat);
        worst_ray = std::max(worst_ray, std::abs(g.y - cpu[i].ray) / cpu[i].ray);
    }
    std::printf("  %zu cases: worst relative |ΔD| flat %.2e, ray differential %.2e\n", cpu.size(), worst_flat,
                worst_ray);
    // Flat: a product of sums of positive terms, a handful of f32 roundings (measured ~2e-7).
    EXPECT_LT(worst_flat, 1e-6);
    // Ray differential: two differential rays of length ~d_L whose cross product cancels near caustics (D ≪
    // (d_V + η d_L)²); measured 3e-6 relative over these roots.
    EXPECT_LT(worst_ray, 1e-3);
}

}  // namespace snell
