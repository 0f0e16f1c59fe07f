// Parity of the whole GPU query, find_connections (shaders/lib/solver/connect.glsl, f32 on the Vulkan device), with
// solver::find_connections (f64) on the committed meshes: root counts and positions per receiver, D and Fresnel T at
// matched roots, over a few thousand receivers (uniform inside each medium, a fifth of them close to the boundary),
// with the scene's light and random lights around the object, and with directional lights (random directions). Also
// the data flattening (gpu::build_solver_data) and the loop budget: the largest per-invocation loop count must stay
// below SNELL_LOOP_BUDGET.
#include "core/rng.h"
#include "gpu/solver_data.h"
#include "scene/gltf_loader.h"
#include "solver/connect.h"
#include "solver/cull.h"
#include "solver/triangle_solve.h"
#include "tests/parity/parity_harness.h"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace snell {

namespace {

using gpu_layout::GpuMedium;
using test::ParityCases;
using test::ParityMode;
using test::round_f32;

double uniform(Rng& rng, double a, double b) { return a + (b - a) * rng.next_double(); }

glm::dvec3 unit_vector(Rng& rng) {
    double z = uniform(rng, -1, 1), ph = uniform(rng, 0, 2 * 3.14159265358979), r = std::sqrt(1 - z * z);
    return {r * std::cos(ph), r * std::sin(ph), z};
}

/// Inside test for a closed mesh by the parity of crossings along a fixed irrational direction (f64).
bool inside_mesh(const solver::BoundaryMesh& mesh, const glm::dvec3& p) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.5773, 0.3141, 0.7539));
    int crossings = 0;
    for (const solver::SolverTriangle& t : mesh.triangles) {
        glm::dvec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, pv = glm::cross(d, e2);
        double det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-300) continue;
        glm::dvec3 tv = p - t.p0;
        double u = glm::dot(tv, pv) / det;
        glm::dvec3 qv = glm::cross(tv, e1);
        double v = glm::dot(d, qv) / det, s = glm::dot(e2, qv) / det;
        crossings += u >= 0 && v >= 0 && u + v <= 1 && s > 0;
    }
    return crossings % 2 == 1;
}

/// Distance from the point at barycentrics uv to the border of the triangle (positive inside).
double edge_distance(const solver::SolverTriangle& t, const glm::dvec3& p) {
    glm::dvec2 uv = solver::barycentrics(t, p);
    double w[3] = {1 - uv.x - uv.y, uv.x, uv.y};
    double twice_area = glm::length(glm::cross(t.p1 - t.p0, t.p2 - t.p0));
    double len[3] = {glm::length(t.p2 - t.p1), glm::length(t.p2 - t.p0), glm::length(t.p1 - t.p0)};
    double m = 1e300;
    for (int i = 0; i < 3; ++i) m = std::min(m, w[i] * twice_area / len[i]);
    return m;
}

struct GpuConnection {
    glm::dvec3 p;
    double D, T, d_v, cos_l;
    uint32_t triangle;
};

struct SceneCase {
    const char* file;
    double int_ior;  ///< 0: as in the file; otherwise the medium's inner index is replaced (the bubble: η < 1)
    int receivers;
    bool at_infinity = false;  ///< directional lights (random unit ω_L) instead of light points
};

struct Agreement {
    double d_error_p99 = 0;
    int receivers = 0, agree = 0, grazing = 0, edge = 0, fold = 0, close = 0, overflow = 0, unexplained = 0, nan = 0;
    uint32_t root_overflows = 0;  ///< the shader's count of roots its full list could not take
    int cpu_roots = 0, gpu_roots = 0;
    size_t most_cpu_roots = 0, most_gpu_roots = 0;  ///< the most roots one receiver had
    uint64_t cpu_root_overflows = 0;                ///< roots the CPU's full list (k_max_connections) could not take
    double worst_p = 0, worst_d = 0, worst_t = 0;
    uint32_t max_loop = 0, budget_hits = 0;
    uint32_t max_consumed = 0;      ///< largest share of lavapipe's limit measured by the probe (serial runs)
    std::vector<uint32_t> loops;    ///< g_loop per receiver
    std::vector<double> d_errors;   ///< |ΔD|/D per matched root
    int accounting_violations = 0;  ///< receivers whose measured consumption exceeded g_loop + the harness's own
    std::vector<std::vector<glm::dvec3>> roots;  ///< the f32 roots per receiver (to compare runs)
};

/// The shader's list: SNELL_MAX_CONNECTIONS connections per receiver (the CPU's k_max_connections, the same constant).
constexpr uint32_t k_gpu_max_connections = gpu_layout::SNELL_MAX_CONNECTIONS;
static_assert(k_gpu_max_connections == solver::k_max_connections, "one root cap for both back ends");
constexpr uint32_t k_connect_stride =
    1 + 4 * k_gpu_max_connections + 1;  // header, the connections' 4 slots each, the probe slot

/// lavapipe's limit consumed by the parity shader around a case that runs no loop (the rng mode): the masked passes
/// through every other mode's loop sites. A case's consumption is bounded by its g_loop plus this.
uint32_t harness_consumption(test::ParityRunner& runner) {
    ParityCases cases;
    cases.u(cases.add(), 0, glm::uvec4(1u, 2u, 3u, 4u));
    test::ParityResults r = runner.run(ParityMode::rng, cases, 8, 4096, true);
    return r.u(0, 7).y;
}

/// A receiver, a light and the mesh whose medium holds the receiver.
struct Query {
    uint32_t mesh, medium;
    glm::dvec3 v, l;  ///< l: the light point, or the unit ω_L towards a light at infinity
    bool close;
    bool at_infinity;
};

/// The receivers and lights of a scene's case, each added to `cases` as well.
std::vector<Query> draw_queries(const SceneCase& sc, const Scene& scene,
                                const std::vector<solver::BoundaryMesh>& meshes, ParityCases& cases) {
    Rng rng(808, 0, 0);
    std::vector<Query> queries;
    for (uint32_t mi = 0; mi < meshes.size(); ++mi) {
        const solver::BoundaryMesh& mesh = meshes[mi];
        const uint32_t medium = scene.boundaries[mesh.boundary].medium;
        glm::dvec3 lo(1e300), hi(-1e300);
        for (const auto& t : mesh.triangles)
            for (const glm::dvec3& p : {t.p0, t.p1, t.p2}) lo = glm::min(lo, p), hi = glm::max(hi, p);
        const int n = sc.receivers / int(meshes.size());
        for (int i = 0; i < n; ++i) {
            Query q;
            q.mesh = mi, q.medium = medium;
            q.close = i % 5 == 0;
            q.at_infinity = sc.at_infinity;
            for (int attempt = 0; attempt < 1000; ++attempt) {
                if (q.close) {
                    // Close to the boundary: a random surface point moved inward by 1e-4–1e-2 of the scale (§10).
                    const auto& t = mesh.triangles[rng.next_u32() % mesh.triangles.size()];
                    double a = rng.next_double(), b = rng.next_double();
                    if (a + b > 1) a = 1 - a, b = 1 - b;
                    glm::dvec3 p = t.p0 + a * (t.p1 - t.p0) + b * (t.p2 - t.p0);
                    q.v = p - std::exp(uniform(rng, std::log(1e-4), std::log(1e-2))) * mesh.scale * t.ng;
                } else {
                    // Draws sequenced in GCC's order (right to left; C++ leaves a call's argument order
                    // unspecified and clang goes left to right), so that every build compares the same receivers.
                    double z = uniform(rng, lo.z, hi.z), y = uniform(rng, lo.y, hi.y), x = uniform(rng, lo.x, hi.x);
                    q.v = glm::dvec3(x, y, z);
                }
                q.v = round_f32(q.v);
                if (inside_mesh(mesh, q.v)) break;
            }
            // Half with the scene's light, half with a light on a sphere 1.5–3 bounding radii around the object.
            // A light at infinity: a random direction ω_L, f32-rounded (both twins see the same, unit to 1e-7).
            if (sc.at_infinity) q.l = unit_vector(rng);
            else if (i % 2 == 0 && !scene.lights.empty()) q.l = scene.lights[0].position;
            else {
                glm::dvec3 dir = unit_vector(rng);  // drawn first, as GCC evaluated the product
                q.l = mesh.bound_center + uniform(rng, 1.5, 3.0) * mesh.bound_radius * dir;
            }
            q.l = round_f32(q.l);
            size_t c = cases.add();
            cases.f(c, 0, glm::vec4(glm::vec3(q.v), 0.0f));
            cases.u(c, 0, glm::uvec4(cases.words()[8 * c].x, cases.words()[8 * c].y, cases.words()[8 * c].z, medium));
            cases.f(c, 1, glm::vec4(glm::vec3(q.l), 0.0f));
            cases.u(c, 7, glm::uvec4(q.at_infinity ? 1u : 0u, 0u, 0u, 0u));
            queries.push_back(q);
        }
    }
    return queries;
}

/// Compares the CPU's connections of query i with the GPU's (`res`) and counts the result in `a`: the same roots,
/// or the hard case that explains the difference.
void compare_receiver(const Query& q, const solver::BoundaryMesh& mesh, const test::ParityResults& res, size_t i,
                      bool serial, uint32_t base, const gpu::SolverData& data, Agreement& a) {
    std::vector<solver::Connection> cpu;
    solver::SolverStats stats;
    solver::find_connections(mesh, q.v, q.l, solver::SolverOptions{}, cpu, stats, q.at_infinity);
    if (serial) {
        glm::uvec4 probe = res.u(i, int(k_connect_stride) - 1);
        a.max_consumed = std::max(a.max_consumed, probe.y);
        a.accounting_violations += probe.y > probe.x + base;
    }
    std::vector<GpuConnection> gpu;
    uint32_t n = std::min(res.u(i, 0).x, k_gpu_max_connections);
    for (uint32_t k = 0; k < n; ++k) {
        glm::vec4 pd = res.f(i, 1 + 4 * int(k)), nt = res.f(i, 2 + 4 * int(k)), legs = res.f(i, 3 + 4 * int(k));
        GpuConnection g{glm::dvec3(glm::vec3(pd)), pd.w, nt.w, legs.x, legs.z, res.u(i, 4 + 4 * int(k)).y};
        if (!std::isfinite(g.D) || !std::isfinite(g.T) || !std::isfinite(g.p.x + g.p.y + g.p.z)) ++a.nan;
        gpu.push_back(g);
    }
    a.loops.push_back(res.u(i, 0).y);
    a.roots.emplace_back();
    for (const GpuConnection& g : gpu) a.roots.back().push_back(g.p);
    ++a.receivers;
    a.cpu_roots += int(cpu.size()), a.gpu_roots += int(gpu.size());
    a.most_cpu_roots = std::max(a.most_cpu_roots, cpu.size()),
    a.most_gpu_roots = std::max(a.most_gpu_roots, gpu.size());
    a.cpu_root_overflows += stats.root_overflows;
    // A match: within 1e-4·S. The f32 Gauss–Newton stops at |F| ≲ 1e-5, which pins P to ~1e-5·d_V/σ (σ the
    // curvature-and-distance factor of J, O(1) on these meshes), and P's coordinates carry ~1e-7·|P|.
    const double tol = 1e-4 * mesh.scale;
    std::vector<bool> used(gpu.size(), false);
    bool same = cpu.size() == gpu.size();
    for (const solver::Connection& c : cpu) {
        int best = -1;
        double bd = 1e300;
        for (size_t k = 0; k < gpu.size(); ++k)
            if (!used[k] && glm::length(gpu[k].p - c.p) < bd) bd = glm::length(gpu[k].p - c.p), best = int(k);
        if (best < 0 || bd > tol) {
            same = false;
            continue;
        }
        used[size_t(best)] = true;
        a.worst_p = std::max(a.worst_p, bd / mesh.scale);
        a.worst_d = std::max(a.worst_d, std::abs(gpu[size_t(best)].D - c.D) / c.D);
        a.d_errors.push_back(std::abs(gpu[size_t(best)].D - c.D) / c.D);
        a.worst_t = std::max(a.worst_t, std::abs(gpu[size_t(best)].T - c.transmittance));
    }
    if (same) {
        ++a.agree;
        return;
    }
    // Explain the difference by the hard case it belongs to (method.md §10), in this order:
    //  * near-grazing: an unmatched root with cos θ_L < 0.05 (T → 0, D → ∞; the f32 residual floor and the
    //    grazing cut c_L > 1e-6 decide such roots differently; their contribution is ≲ 5% of a normal one);
    //  * edge band: an unmatched root within 2β_f32 = 2·max(1e-5·S, 1e-4·d_V) of its triangle's border, where the
    //    f32 half-open test (band β_f32) and the f64 one (band 1e-9·d_V) assign it differently on flat facets;
    //  * fold: two roots of the receiver (either list) within 2% of S, where roots merge at a caustic (det J → 0)
    //    and neither precision resolves them reliably;
    //  * receiver close to the boundary (d_V < 1e-2·S: the sub-triangle and ε_len regime of §10);
    //  * root overflow: f64 found more than the shader's list holds (SNELL_MAX_CONNECTIONS = 16, the CPU's cap too)
    //    and f32 kept a full list, the rest counted in SNELL_COUNTER_ROOT_OVERFLOW (checked in compare_scene). At 8
    //    it was seen under a sun on the bumpy sphere, whose bumps focus a collimated beam onto up to 12 roots per
    //    receiver; at 16 the test requires that it never happens.
    bool grazing = false, edge = false, fold = false, close = false;
    auto classify = [&](const glm::dvec3& p, double cos_l, double d_v, uint32_t tri, bool gpu_tri) {
        grazing |= cos_l < 0.05;
        const solver::SolverTriangle& t = gpu_tri ? test::cpu_triangle(data.triangles[tri]) : mesh.triangles[tri];
        double beta = std::max(1e-5 * mesh.scale, 1e-4 * d_v);
        edge |= std::abs(edge_distance(t, p)) < 2 * beta;
        close |= d_v < 1e-2 * mesh.scale;
    };
    for (const solver::Connection& c : cpu) {
        bool matched = false;
        for (const GpuConnection& g : gpu) matched |= glm::length(g.p - c.p) <= tol;
        if (!matched) classify(c.p, c.cos_l, c.d_v, c.triangle, false);
    }
    for (size_t k = 0; k < gpu.size(); ++k)
        if (!used[k]) classify(gpu[k].p, gpu[k].cos_l, gpu[k].d_v, gpu[k].triangle, true);
    for (size_t x = 0; x < cpu.size(); ++x)
        for (size_t y = x + 1; y < cpu.size(); ++y) fold |= glm::length(cpu[x].p - cpu[y].p) < 0.02 * mesh.scale;
    for (size_t x = 0; x < gpu.size(); ++x)
        for (size_t y = x + 1; y < gpu.size(); ++y) fold |= glm::length(gpu[x].p - gpu[y].p) < 0.02 * mesh.scale;
    const bool overflow = gpu.size() == k_gpu_max_connections && cpu.size() > k_gpu_max_connections;
    if (overflow) ++a.overflow;
    else if (grazing) ++a.grazing;
    else if (edge) ++a.edge;
    else if (fold) ++a.fold;
    else if (close || q.close) ++a.close;
    else {
        ++a.unexplained;
        std::printf("    unexplained: V (%.7g, %.7g, %.7g) L (%.7g, %.7g, %.7g): f64 %zu roots, f32 %zu\n", q.v.x,
                    q.v.y, q.v.z, q.l.x, q.l.y, q.l.z, cpu.size(), gpu.size());
        for (const solver::Connection& c : cpu)
            std::printf("      f64 P (%.7g, %.7g, %.7g) cos_l %.3g tri %u\n", c.p.x, c.p.y, c.p.z, c.cos_l, c.triangle);
        for (const GpuConnection& g : gpu)
            std::printf("      f32 P (%.7g, %.7g, %.7g) cos_l %.3g tri %u\n", g.p.x, g.p.y, g.p.z, g.cos_l, g.triangle);
    }
}

/// Prints a scene's agreement and sets its |ΔD|/D 99th percentile.
void summarize(const SceneCase& sc, bool serial, uint32_t base, Agreement& a) {
    std::printf(
        "  %-28s %5d receivers: agree %5d (%.2f%%); exceptions: grazing %d, edge band %d, fold %d, close to the "
        "boundary %d, root overflow %d (counted %u), unexplained %d\n",
        (std::string(sc.file) + (sc.int_ior > 0 ? " (bubble)" : "") + (sc.at_infinity ? " (sun)" : "")).c_str(),
        a.receivers, a.agree, 100.0 * a.agree / std::max(1, a.receivers), a.grazing, a.edge, a.fold, a.close,
        a.overflow, a.root_overflows, a.unexplained);
    std::printf(
        "  %-28s roots f64 %d, f32 %d (at most %zu and %zu per receiver); worst matched |ΔP|/S %.2e, |ΔD|/D %.2e, |ΔT| %.2e; max g_loop %u, budget hits %u",
        "", a.cpu_roots, a.gpu_roots, a.most_cpu_roots, a.most_gpu_roots, a.worst_p, a.worst_d, a.worst_t, a.max_loop,
        a.budget_hits);
    if (serial)
        std::printf("; lavapipe limit consumed at most %u (harness %u), accounting violations %d", a.max_consumed, base,
                    a.accounting_violations);
    std::printf("\n");
    std::vector<uint32_t> loops = a.loops;
    std::sort(loops.begin(), loops.end());
    std::vector<double> de = a.d_errors;
    std::sort(de.begin(), de.end());
    if (!de.empty()) a.d_error_p99 = de[de.size() * 99 / 100];
    if (!loops.empty() && !de.empty())
        std::printf("  %-28s g_loop median %u, 99th percentile %u, max %u; |ΔD|/D median %.1e, 99th percentile %.1e\n",
                    "", loops[loops.size() / 2], loops[loops.size() * 99 / 100], loops.back(), de[de.size() / 2],
                    de[de.size() * 99 / 100]);
}

Agreement compare_scene(const SceneCase& sc, bool serial) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + sc.file);
    if (sc.int_ior > 0)
        for (Medium& m : scene.media) m.int_ior = sc.int_ior;
    std::vector<solver::BoundaryMesh> meshes;
    for (uint32_t b = 0; b < scene.boundaries.size(); ++b) meshes.push_back(solver::build_boundary_mesh(scene, b));
    gpu::SolverData data = gpu::build_solver_data(scene, meshes);
    test::ParityRunner& runner = serial ? *test::parity_runner_serial() : *test::parity_runner();
    runner.set_solver_data(data.nodes, data.triangles, data.media);
    runner.reset_counters();

    ParityCases cases;
    const std::vector<Query> queries = draw_queries(sc, scene, meshes, cases);
    // Small dispatches: one bumpy-sphere query costs lavapipe ~1 ms, and no fence wait may near its timeout. Serial
    // runs (one invocation per workgroup) also probe how much of lavapipe's limit each query consumed.
    const uint32_t base = serial ? harness_consumption(runner) : 0;
    test::ParityResults res = runner.run(ParityMode::connect, cases, k_connect_stride, 256, serial);
    std::vector<uint32_t> counters = runner.counters();

    Agreement a;
    a.max_loop = counters[gpu_layout::SNELL_COUNTER_MAX_LOOP];
    a.budget_hits = counters[gpu_layout::SNELL_COUNTER_BUDGET_HITS];
    a.root_overflows = counters[gpu_layout::SNELL_COUNTER_ROOT_OVERFLOW];
    for (size_t i = 0; i < queries.size(); ++i)
        compare_receiver(queries[i], meshes[queries[i].mesh], res, i, serial, base, data, a);
    summarize(sc, serial, base, a);
    return a;
}

}  // namespace

TEST(SolverData, FlattensMeshesWithOffsetsAndConservativeBounds) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/glass_tile.glb");
    std::vector<solver::BoundaryMesh> meshes;
    for (uint32_t b = 0; b < scene.boundaries.size(); ++b) meshes.push_back(solver::build_boundary_mesh(scene, b));
    // Twice the same boundary: the second copy's indices must be offset by the first's sizes.
    meshes.push_back(meshes[0]);
    gpu::SolverData d = gpu::build_solver_data(scene, meshes);
    const solver::BoundaryMesh& m = meshes[0];
    ASSERT_EQ(d.nodes.size(), 2 * m.nodes.size());
    ASSERT_EQ(d.triangles.size(), 2 * m.triangles.size());
    const uint32_t n0 = uint32_t(m.nodes.size()), t0 = uint32_t(m.triangles.size());
    for (uint32_t copy = 0; copy < 2; ++copy)
        for (uint32_t i = 0; i < n0; ++i) {
            const auto& g = d.nodes[copy * n0 + i];
            const solver::PnNode& n = m.nodes[i];
            if (n.leaf()) {
                EXPECT_EQ(g.link.z, 1u);
                EXPECT_EQ(g.link.x, n.first + copy * t0);
                EXPECT_EQ(g.link.y, n.count);
            } else {
                EXPECT_EQ(g.link.z, 0u);
                EXPECT_EQ(g.link.x, n.left + copy * n0);
                EXPECT_EQ(g.link.y, n.right + copy * n0);
            }
            // The f32 sphere still holds every vertex the f64 one holds (centre rounding covered by the widening).
            EXPECT_GE(double(g.lo_radius.w), n.radius + glm::length(glm::dvec3(glm::vec3(g.center_cos)) - n.center));
            EXPECT_FLOAT_EQ(g.center_cos.w, float(n.cone.cos_angle));
            EXPECT_FLOAT_EQ(g.axis_sin.w, float(n.cone.sin_angle));
        }
    for (uint32_t i = 0; i < t0; ++i) {
        const auto& g = d.triangles[i];
        const solver::SolverTriangle& t = m.triangles[i];
        EXPECT_EQ((g.info.x & gpu_layout::SNELL_TRI_FLAT) != 0, t.flat);
        EXPECT_EQ(g.info.y, t.owns_edge);
        EXPECT_EQ(g.info.z, t.owns_vertex);
        EXPECT_EQ(g.info.w, t.scene_triangle);
        EXPECT_GE(double(g.center_radius.w), t.radius + glm::length(glm::dvec3(glm::vec3(g.center_radius)) - t.center));
        EXPECT_FLOAT_EQ(g.cone_cs.x, float(t.cone.cos_angle));
        // Vertices are the scene's own f32 positions, bit for bit.
        EXPECT_EQ(glm::dvec3(glm::vec3(g.p0)), t.p0);
    }
    const GpuMedium& med = d.media[scene.boundaries[0].medium];
    EXPECT_EQ(med.range.x, n0);  // the later copy wins the medium's entry
    EXPECT_EQ(med.range.y, t0);
    EXPECT_EQ(med.range.z, t0);
    EXPECT_NE(med.range.w & gpu_layout::SNELL_MEDIUM_HAS_SHADING, 0u);
    EXPECT_NE(med.range.w & gpu_layout::SNELL_MEDIUM_HAS_FLAT, 0u);
    EXPECT_FLOAT_EQ(med.scale.x, float(m.scale));
    EXPECT_FLOAT_EQ(med.scale.y, float(1e-5 * m.scale));
    EXPECT_FLOAT_EQ(med.sigma_a_eta.w, float(m.eta));
    EXPECT_TRUE(d.any_shading && d.any_flat && !d.any_index_matched);
    EXPECT_EQ(d.f32_slivers, 0u) << "a committed asset has triangles the f32 sliver test would skip";
}

const SceneCase k_scenes[] = {
    {"bumpy_sphere.glb", 0.0, 1500},
    {"bumpy_sphere.glb", 1.0 / 1.33, 500},  // η < 1: a bubble of air in water
    {"cuboctahedron.glb", 0.0, 800},
    {"glass_tile.glb", 0.0, 1000},
    {"index_matched_box.glb", 0.0, 300},
    // Directional lights (method.md §8.4): Gauss–Newton with a fixed ω_L and D∞ on the curved meshes, the closed-form
    // flat root, the straight beam of an index-matched boundary, and the culls' cone from V instead of the spindle.
    {"bumpy_sphere.glb", 0.0, 600, true},
    {"bumpy_sphere.glb", 1.0 / 1.33, 300, true},
    {"cuboctahedron.glb", 0.0, 400, true},
    {"glass_tile.glb", 0.0, 500, true},
    {"index_matched_box.glb", 0.0, 200, true},
};

TEST(ConnectParity, CommittedMeshesAgreePerReceiver) {
    SNELL_PARITY_REQUIRE_VULKAN();
    // One invocation per workgroup: lavapipe's loop limit then applies to the invocation alone, which is what g_loop
    // bounds (solver_types.glsl); SimdGroupsShareTheLoopLimit below shows what happens with 64.
    Agreement total;
    for (const SceneCase& sc : k_scenes) {
        Agreement a = compare_scene(sc, true);
        total.receivers += a.receivers, total.agree += a.agree, total.unexplained += a.unexplained, total.nan += a.nan;
        total.max_loop = std::max(total.max_loop, a.max_loop), total.budget_hits += a.budget_hits;
        total.max_consumed = std::max(total.max_consumed, a.max_consumed);
        EXPECT_EQ(a.nan, 0) << sc.file;
        // 99.5% of receivers have the same roots; the rest are the explained hard cases listed above.
        EXPECT_GE(a.agree, int(std::ceil(0.995 * a.receivers))) << sc.file;
        EXPECT_EQ(a.unexplained, 0) << sc.file;
        // A root lost to the shader's full list is counted, never silent; and with 16 none is lost, on either back
        // end (the sun on the bumpy sphere reaches 12 roots at one receiver, past the 8 the shader kept before).
        EXPECT_GE(a.root_overflows, uint32_t(a.overflow)) << sc.file;
        EXPECT_EQ(a.root_overflows, 0u) << sc.file << ": the shader lost roots to its full list";
        EXPECT_EQ(a.cpu_root_overflows, 0u) << sc.file << ": the CPU lost roots to its full list";
        EXPECT_EQ(a.budget_hits, 0u) << sc.file << ": an invocation ran out of its loop budget";
        // g_loop (plus the harness's own masked loops) bounds what lavapipe really counted, so no loop was cut short
        // without the shader knowing.
        EXPECT_EQ(a.accounting_violations, 0) << sc.file << ": lavapipe counted more loop iterations than g_loop";
        // D at matched roots: f32 positions and legs give ~1e-7 relative (the median); near a fold D → 0 and its
        // relative error grows without bound (47% at one bumpy-sphere root), so the tail is bounded at the 99th
        // percentile (measured ≤ 3e-4).
        EXPECT_LT(a.d_error_p99, 1e-3) << sc.file;
        // T at matched roots: measured ≤ 2.4e-4, from roots 1e-5·S apart where T is steep (near grazing).
        EXPECT_LT(a.worst_t, 1e-3) << sc.file;
    }
    std::printf(
        "  total %d receivers, agree %d (%.2f%%), largest g_loop %u and largest consumption %u of lavapipe's 65535 "
        "(budget %u)\n",
        total.receivers, total.agree, 100.0 * total.agree / total.receivers, total.max_loop, total.max_consumed,
        gpu_layout::SNELL_LOOP_BUDGET);
    // The loop budget: the largest per-invocation loop count stays below SNELL_LOOP_BUDGET.
    EXPECT_LT(total.max_loop, gpu_layout::SNELL_LOOP_BUDGET);
    EXPECT_LT(total.max_consumed, 65535u);
}

/// The GPU's connections of one receiver on `runner` (the connect mode), as (P, triangle).
std::vector<std::pair<glm::dvec3, uint32_t>> gpu_roots_of(test::ParityRunner& runner, uint32_t medium,
                                                          const glm::dvec3& v, const glm::dvec3& l) {
    ParityCases cases;
    size_t c = cases.add();
    cases.f(c, 0, glm::vec4(glm::vec3(v), 0.0f));
    cases.u(c, 0, glm::uvec4(cases.words()[0].x, cases.words()[0].y, cases.words()[0].z, medium));
    cases.f(c, 1, glm::vec4(glm::vec3(l), 0.0f));
    test::ParityResults res = runner.run(ParityMode::connect, cases, k_connect_stride, 1, false);
    std::vector<std::pair<glm::dvec3, uint32_t>> out;
    for (uint32_t k = 0; k < std::min(res.u(0, 0).x, k_gpu_max_connections); ++k)
        out.emplace_back(glm::dvec3(glm::vec3(res.f(0, 1 + 4 * int(k)))), res.u(0, 4 + 4 * int(k)).y);
    return out;
}

TEST(ConnectParity, F64ConfirmationRejectsGhostRoots) {
    SNELL_PARITY_REQUIRE_VULKAN();
    if (!test::parity_context()->float64_enabled()) GTEST_SKIP() << "this Vulkan device has no shaderFloat64";
    // The Vulkan twin's ghost root (docs/benchmarks.md §5.1): for this receiver of sphere_1280 (the eye sample of
    // pixel (8, 30) of `snell render assets/sphere_1280.glb --spp 9 --size 48x48 --seed 4 --anchors 8`) the f32
    // Gauss-Newton accepts a minimum of |F| = 4.1e-6 < τ_F on triangle 260, past the fold where the two real roots
    // (triangles 261 and 262, the CPU's) meet. The f64 confirmation must reject it and keep the two; the f32-only
    // shader must still show it, or this test no longer exercises the fault.
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/sphere_1280.glb");
    std::vector<solver::BoundaryMesh> meshes{solver::build_boundary_mesh(scene, 0)};
    gpu::SolverData data = gpu::build_solver_data(scene, meshes);
    const glm::dvec3 v(round_f32(-0.60464436), round_f32(-0.20893833), round_f32(-0.20152664));
    const glm::dvec3 l = glm::dvec3(glm::vec3(scene.lights.at(0).position));
    const uint32_t medium = scene.boundaries[0].medium;
    std::vector<solver::Connection> cpu;
    solver::SolverStats stats;
    solver::find_connections(meshes[0], v, l, solver::SolverOptions{}, cpu, stats, false);
    ASSERT_EQ(cpu.size(), 2u);
    auto run = [&](test::ParityRunner& r) {
        r.set_solver_data(data.nodes, data.triangles, data.media);
        return gpu_roots_of(r, medium, v, l);
    };
    const auto f32 = run(*test::parity_runner_serial_f32());
    const auto f64 = run(*test::parity_runner_serial());
    ASSERT_TRUE(test::parity_runner_serial()->f64());
    // The match radius of compare_receiver: 1e-4·S.
    const double tol = 1e-4 * meshes[0].scale;
    auto unmatched = [&](const std::vector<std::pair<glm::dvec3, uint32_t>>& gpu) {
        int n = 0;
        for (const auto& [p, tri] : gpu) {
            bool matched = false;
            for (const solver::Connection& c : cpu) matched |= glm::length(p - c.p) < tol;
            n += !matched;
        }
        return n;
    };
    EXPECT_GE(unmatched(f32), 1) << "the f32 shader no longer finds the ghost root: this test has lost its fault";
    EXPECT_EQ(unmatched(f64), 0);
    EXPECT_EQ(f64.size(), cpu.size());
}

TEST(ConnectParity, SimdGroupsShareTheLoopLimit) {
    SNELL_PARITY_REQUIRE_VULKAN();
    // lavapipe runs 8 invocations per SIMD group and counts the GROUP's loop iterations against one limit of 65 535;
    // with divergent receivers the group's count is up to the sum of its lanes' g_loop, so a heavy group loses loop
    // iterations silently although every lane's g_loop is far below the budget. Measured here, scene by scene, as
    // the receivers whose roots differ between workgroups of 64 and of 1 (the light, cheap scenes must not differ).
    for (const SceneCase& sc : k_scenes) {
        Agreement wide = compare_scene(sc, false), serial = compare_scene(sc, true);
        int differ = 0;
        for (size_t i = 0; i < wide.roots.size(); ++i) differ += wide.roots[i] != serial.roots[i];
        std::printf(
            "  %-28s receivers whose roots differ between workgroups of 64 and 1: %d of %d (largest g_loop %u)\n",
            sc.file, differ, wide.receivers, serial.max_loop);
        // 8 lanes at the scene's largest g_loop fit in the limit: no silent truncation can occur.
        if (8u * serial.max_loop < 65535u) {
            EXPECT_EQ(differ, 0) << sc.file;
        }
    }
}

}  // namespace snell
