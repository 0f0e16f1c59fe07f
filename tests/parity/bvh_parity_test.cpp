// The GPU's scene BVH (host build gpu::build_gpu_scene, traversal shaders/lib/bvh.glsl through shaders/parity_bvh.comp
// on the Vulkan device) against Embree (cpu::EmbreeScene) by AOVs free of Monte Carlo noise, the testing.md layer 4
// promise: on every committed scene, the same f32 rays (the camera's primary rays on a 64×64 grid, rays from random
// points of each medium's bounds, rays spawned from surfaces as the renderers spawn them, and shadow segments) must
// agree per ray on hit or miss, scene primitive id and hit distance, with the exceptions the rules below explain.
// Negative controls (a corrupted node bound, perturbed primitive ids, shifted rays) show that the comparison fails.
#include "core/rng.h"
#include "cpu/embree_scene.h"
#include "gpu/gpu_scene.h"
#include "scene/gltf_loader.h"
#include "solver/boundary_mesh.h"
#include "spirv/parity_bvh.h"
#include "tests/parity/parity_harness.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <memory>
#include <string>
#include <vector>

namespace snell {

namespace {

using namespace gpu_layout;

/// One ray in f32, as both sides receive it: Embree gets these floats widened to f64 and narrowed back, bit for bit.
struct Ray {
    glm::vec3 o, d;
    float t_min = 0.0f, t_max = 1e30f;
};

/// What the GPU returned for one ray.
struct GpuHit {
    bool hit = false;
    float t = 0.0f;
    uint32_t id = SNELL_NO_TRIANGLE;  ///< scene triangle index (GpuTriangle::info.w of the leaf-order triangle)
    uint32_t loop = 0;                ///< g_loop of the invocation
};

/// parity_bvh.comp over the GPU arrays of one scene.
class BvhRunner {
public:
    BvhRunner(gpu::Context& ctx, const gpu::GpuSceneData& data)
        : m_ctx(ctx), m_dummy(ctx, 16), m_nodes(ctx, std::max<size_t>(16, data.bvh.size() * sizeof(GpuBvhNode))),
          m_tris(ctx, std::max<size_t>(16, data.triangles.size() * sizeof(GpuTriangle))),
          m_counters(ctx, SNELL_COUNTER_COUNT * sizeof(uint32_t)) {
        m_pipeline = std::make_unique<gpu::ComputePipeline>(ctx, spirv::parity_bvh.data, spirv::parity_bvh.size,
                                                            SNELL_BINDING_COUNT, uint32_t(sizeof(glm::uvec4)));
        m_dummy.fill_zero();
        m_counters.fill_zero();
        m_nodes.upload(data.bvh);
        m_tris.upload(data.triangles);
    }

    /// Closest hits (or any hits) of every ray, in dispatches of 4096 rays (tens of ms on lavapipe).
    std::vector<GpuHit> run(const std::vector<Ray>& rays, bool any_hit) {
        std::vector<GpuHit> out(rays.size());
        if (rays.empty()) return out;
        std::vector<glm::vec4> in;
        for (const Ray& r : rays) in.push_back(glm::vec4(r.o, r.t_min)), in.push_back(glm::vec4(r.d, r.t_max));
        gpu::Buffer in_buf(m_ctx, in.size() * sizeof(glm::vec4)), res(m_ctx, 2 * rays.size() * sizeof(glm::uvec4));
        in_buf.upload(in);
        res.fill_zero();
        std::vector<const gpu::Buffer*> b(SNELL_BINDING_COUNT, &m_dummy);
        b[SNELL_BINDING_FRAME] = &in_buf, b[SNELL_BINDING_ACCUM_MEAN] = &res;  // parity_bvh.comp's rays and results
        b[SNELL_BINDING_BVH] = &m_nodes, b[SNELL_BINDING_TRIANGLES] = &m_tris, b[SNELL_BINDING_COUNTERS] = &m_counters;
        m_pipeline->bind(b);
        const uint32_t n = uint32_t(rays.size()), chunk = 4096;
        for (uint32_t first = 0; first < n; first += chunk) {
            glm::uvec4 push(any_hit ? 1u : 0u, n, first, 0u);
            m_ctx.run_commands([&](VkCommandBuffer cb) {
                m_pipeline->record(cb, &push, (std::min(chunk, n - first) + 63) / 64);
                gpu::compute_barrier(cb);
            });
        }
        std::vector<glm::uvec4> words(2 * rays.size());
        res.download(words.data(), words.size() * sizeof(glm::uvec4));
        for (size_t i = 0; i < rays.size(); ++i) {
            const glm::uvec4& w = words[2 * i];
            out[i].hit = w.x != 0;
            std::memcpy(&out[i].t, &w.y, sizeof(float));
            out[i].id = w.z, out[i].loop = w.w;
        }
        return out;
    }

    std::vector<uint32_t> counters() {
        std::vector<uint32_t> c(SNELL_COUNTER_COUNT);
        m_counters.download(c.data(), c.size() * sizeof(uint32_t));
        return c;
    }

private:
    gpu::Context& m_ctx;
    std::unique_ptr<gpu::ComputePipeline> m_pipeline;
    gpu::Buffer m_dummy, m_nodes, m_tris, m_counters;
};

/// A scene with everything both sides need: the GPU arrays as the renderer builds them, and Embree's scene.
struct SceneSetup {
    Scene scene;
    gpu::GpuSceneData data;
    std::unique_ptr<cpu::EmbreeScene> embree;
    double eps = 0;  ///< the renderers' ray epsilon, 1e-5 of the scene's bounding-box diagonal
};

std::unique_ptr<SceneSetup> load_setup(const std::string& name) {
    auto s = std::make_unique<SceneSetup>();
    s->scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + name + ".glb");
    std::vector<solver::BoundaryMesh> meshes;
    for (uint32_t b = 0; b < s->scene.boundaries.size(); ++b)
        meshes.push_back(solver::build_boundary_mesh(s->scene, b));
    s->data = gpu::build_gpu_scene(s->scene, meshes);
    s->embree = std::make_unique<cpu::EmbreeScene>(s->scene);
    s->eps = 1e-5 * s->data.scale;  // gpu_renderer.cpp and cpu_renderer.cpp
    return s;
}

double uniform(Rng& rng, double a, double b) { return a + (b - a) * rng.next_double(); }

glm::dvec3 unit_vector(Rng& rng) {
    double ph = uniform(rng, 0, 2 * 3.14159265358979), z = uniform(rng, -1, 1), r = std::sqrt(1 - z * z);
    return {r * std::cos(ph), r * std::sin(ph), z};
}

glm::dvec3 uniform_in(Rng& rng, const Bounds3& b) {
    double x = uniform(rng, b.lo.x, b.hi.x), y = uniform(rng, b.lo.y, b.hi.y), z = uniform(rng, b.lo.z, b.hi.z);
    return {x, y, z};
}

Ray make_ray(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max) {
    return {glm::vec3(o), glm::vec3(glm::normalize(d)), float(t_min), float(t_max)};
}

/// The closest-hit rays of a scene: the camera's primary rays through the centres of a 64×64 grid (from the near
/// plane, as both renderers start them), 2048 rays from uniform points of the media's bounding boxes in uniform
/// directions, and 1024 rays spawned ε off a uniform point of a uniform triangle (either side), as secondary rays are.
std::vector<Ray> closest_hit_rays(const SceneSetup& s) {
    std::vector<Ray> rays;
    const Camera& c = s.scene.camera;
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i)
            rays.push_back(make_ray(c.position, c.ray_direction((i + 0.5) / 64, (j + 0.5) / 64, 1.0), c.znear, 1e30));
    Rng rng(4242, 0, 0);
    const Scene& sc = s.scene;
    const size_t boundaries = std::max<size_t>(1, sc.boundaries.size());
    for (size_t b = 0; b < boundaries; ++b) {
        const uint32_t first = sc.boundaries.empty() ? 0 : sc.boundaries[b].first_triangle;
        const uint32_t count = sc.boundaries.empty() ? uint32_t(sc.triangles.size()) : sc.boundaries[b].triangle_count;
        Bounds3 box = triangle_bounds(sc, first, count);
        for (size_t k = 0; k < 2048 / boundaries; ++k) {
            glm::dvec3 o = uniform_in(rng, box);
            rays.push_back(make_ray(o, unit_vector(rng), s.eps, 1e30));
        }
    }
    for (int k = 0; k < 1024; ++k) {
        const glm::uvec3 t = sc.triangles[rng.next_u32() % sc.triangles.size()];
        glm::dvec3 p0 = sc.positions[t.x], p1 = sc.positions[t.y], p2 = sc.positions[t.z];
        double a = rng.next_double(), b = rng.next_double();
        if (a + b > 1) a = 1 - a, b = 1 - b;
        glm::dvec3 ng = glm::normalize(glm::cross(p1 - p0, p2 - p0));
        glm::dvec3 o = p0 + a * (p1 - p0) + b * (p2 - p0) + (rng.next_u32() % 2 ? 1.0 : -1.0) * s.eps * ng;
        rays.push_back(make_ray(o, unit_vector(rng), s.eps, 1e30));
    }
    return rays;
}

/// Shadow segments between uniform points of the scene's bounds grown by 10%, shortened by ε at both ends
/// (segment_clear and the CPU's occlusion test).
std::vector<Ray> segments(const SceneSetup& s) {
    Bounds3 box = triangle_bounds(s.scene, 0, uint32_t(s.scene.triangles.size()));
    glm::dvec3 grow = 0.05 * (box.hi - box.lo);
    box.lo -= grow, box.hi += grow;
    Rng rng(4343, 0, 0);
    std::vector<Ray> rays;
    for (int k = 0; k < 1024; ++k) {
        glm::dvec3 a = uniform_in(rng, box), b = uniform_in(rng, box);
        double len = glm::length(b - a);
        if (len <= 4 * s.eps) continue;
        rays.push_back(make_ray(a, b - a, s.eps, len - s.eps));
    }
    return rays;
}

/// Where a ray (f64) crosses a triangle's plane, and how far that point is from the triangle's border.
struct Crossing {
    double t = 1e300;
    double cos = 0;         ///< |cos| of the angle between the ray and the triangle's normal
    double border = 1e300;  ///< distance from the crossing to the nearest edge
    bool inside = false;    ///< the crossing lies in the closed triangle
};

double segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    glm::dvec3 e = b - a;
    double s = std::clamp(glm::dot(p - a, e) / std::max(glm::dot(e, e), 1e-300), 0.0, 1.0);
    return glm::length(p - (a + s * e));
}

Crossing crossing(const Scene& sc, uint32_t tri, const Ray& r) {
    Crossing c;
    const glm::uvec3 t = sc.triangles[tri];
    glm::dvec3 p0 = sc.positions[t.x], p1 = sc.positions[t.y], p2 = sc.positions[t.z], o = r.o, d = r.d;
    glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
    double den = glm::dot(n, d);
    if (std::abs(den) < 1e-300) return c;
    c.t = glm::dot(n, p0 - o) / den;
    c.cos = std::abs(den) / glm::length(n);
    glm::dvec3 p = o + c.t * d;
    double w0 = glm::dot(glm::cross(p2 - p1, p - p1), n), w1 = glm::dot(glm::cross(p0 - p2, p - p2), n);
    double w2 = glm::dot(glm::cross(p1 - p0, p - p0), n);
    c.inside = w0 >= 0 && w1 >= 0 && w2 >= 0;
    c.border = std::min({segment_distance(p, p1, p2), segment_distance(p, p2, p0), segment_distance(p, p0, p1)});
    return c;
}

/// The f32 resolution of a hit at distance t along ray r: one unit of f32 rounding of the coordinates involved,
/// 2^-24·(|o| + t) (both sides carry the origin and the hit point in f32).
double f32_scale(const Ray& r, double t) { return 5.96e-8 * (glm::length(glm::dvec3(r.o)) + std::abs(t)); }

// The rules, in units of f32_scale (calibrated on the committed scenes; see the test's printout):
//  * a tie: the two sides name different triangles, both of which the ray crosses (in f64) within k_tie units of
//    their closed area and within k_tie units of each other along the ray: a shared edge or vertex, or two surfaces
//    in contact, where which one wins is decided by f32 rounding; the distances then agree as well;
//  * an edge pass: one side hits a triangle that the ray crosses within k_tie units of its border (or within k_tie
//    units of an end of the ray's range, where the two compare differently rounded distances), and the other side
//    misses or hits something farther (beyond the distance rule): it passed through that edge. The GPU's f32
//    Möller–Trumbore test was not watertight (a ray through the diagonal of a quad failed both triangles' tests)
//    until its edges were widened by 1e-6 (shaders/lib/bvh.glsl); the passes are counted per side and bounded,
//    since on a closed boundary each one is a crack;
//  * the distance on the same triangle (or a tie): |t_gpu − t_embree| ≤ k_distance units / |cos θ|, θ the angle
//    between the ray and the triangle's normal: each side places the hit point within a few units of the plane, and
//    along the ray that error grows as 1/|cos θ| (grazing rays; |cos θ| floored at 1e-3).
// Measured on the 20 committed scenes (163,840 rays): the largest distance error on the same triangle is 16.3 units
// (glass_tile's random rays; 9.5 for primary rays), so 64 leaves a factor 4; the 4 ties and 4 edge passes (all on
// flat_slab and its twin) lie 0.10–0.33 units from an edge, and 64 units is still ~4e-6 of |o| + t, far below any
// geometric feature of the scenes (the controls below show that a wrong id or a 1e-4 shift is not excused).
constexpr double k_tie = 64.0;
constexpr double k_distance = 64.0;

/// Agreement of one set of rays.
struct Tally {
    int rays = 0, hit_both = 0, miss_both = 0;
    int gpu_pass = 0, embree_pass = 0;  ///< edge passes: the GPU (Embree) missed an edge hit or hit farther
    int hit_miss_unexplained = 0;       ///< one side hit, the other did not, and no edge explains it
    int id_equal = 0, id_tie = 0, id_unexplained = 0;
    int distance_unexplained = 0;
    double max_distance_units = 0;  ///< largest |Δt|·|cos θ| / f32_scale over hits on the same triangle
    double max_distance_rel = 0;    ///< the same as |Δt| / t
    void add(const Tally& o) {
        rays += o.rays, hit_both += o.hit_both, miss_both += o.miss_both;
        gpu_pass += o.gpu_pass, embree_pass += o.embree_pass;
        hit_miss_unexplained += o.hit_miss_unexplained, id_equal += o.id_equal, id_tie += o.id_tie;
        id_unexplained += o.id_unexplained, distance_unexplained += o.distance_unexplained;
        max_distance_units = std::max(max_distance_units, o.max_distance_units);
        max_distance_rel = std::max(max_distance_rel, o.max_distance_rel);
    }
    int unexplained() const { return hit_miss_unexplained + id_unexplained + distance_unexplained; }
};

/// The ray crosses `tri` within k_tie units of its border or of an end of its range: an edge hit (see the rules).
bool edge_hit(const Scene& sc, uint32_t tri, const Ray& r) {
    Crossing c = crossing(sc, tri, r);
    double unit = f32_scale(r, c.t);
    bool near_end = std::abs(c.t - r.t_min) <= k_tie * unit || std::abs(c.t - r.t_max) <= k_tie * unit;
    return c.border <= k_tie * unit || near_end;
}

/// Compares the GPU's closest hits with Embree's, ray by ray; `verbose` prints the first unexplained rays.
Tally compare_closest(const SceneSetup& s, const std::vector<Ray>& rays, const std::vector<GpuHit>& gpu, bool verbose) {
    Tally a;
    int printed = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        cpu::Hit e = s.embree->intersect(glm::dvec3(r.o), glm::dvec3(r.d), r.t_min, r.t_max);
        const GpuHit& g = gpu[i];
        ++a.rays;
        const char* why = nullptr;
        if (!e.hit && !g.hit) {
            ++a.miss_both;
            continue;
        }
        if (e.hit != g.hit) {
            if (edge_hit(s.scene, e.hit ? e.triangle : g.id, r)) ++(e.hit ? a.gpu_pass : a.embree_pass);
            else ++a.hit_miss_unexplained, why = "unexplained hit/miss";
        } else {
            ++a.hit_both;
            const double dt = std::abs(double(g.t) - e.t), unit = f32_scale(r, e.t);
            if (g.id == e.triangle) {
                ++a.id_equal;
                const double units = dt * std::max(crossing(s.scene, e.triangle, r).cos, 1e-3) / unit;
                a.max_distance_units = std::max(a.max_distance_units, units);
                a.max_distance_rel = std::max(a.max_distance_rel, dt / std::max(e.t, 1e-30));
                if (units > k_distance) ++a.distance_unexplained, why = "unexplained distance";
            } else if (g.id < s.scene.triangles.size()) {
                Crossing cg = crossing(s.scene, g.id, r), ce = crossing(s.scene, e.triangle, r);
                auto near_area = [&](const Crossing& c) { return c.inside || c.border <= k_tie * unit; };
                const bool gpu_nearer = double(g.t) < e.t;
                if (near_area(cg) && near_area(ce) && std::abs(cg.t - ce.t) <= k_tie * unit) {
                    ++a.id_tie;
                    if (dt * std::max(ce.cos, 1e-3) > k_distance * unit)
                        ++a.distance_unexplained, why = "unexplained distance at a tie";
                } else if (dt * std::max(ce.cos, 1e-3) > k_distance * unit &&
                           edge_hit(s.scene, gpu_nearer ? g.id : e.triangle, r)) {
                    ++(gpu_nearer ? a.embree_pass : a.gpu_pass);
                    why = "edge pass (explained)";
                } else {
                    ++a.id_unexplained, why = "unexplained primitive id";
                }
            } else {
                ++a.id_unexplained, why = "unexplained primitive id (out of range)";
            }
        }
        if (why && verbose && printed++ < 5)
            std::printf("    %s: o (%.8g, %.8g, %.8g) d (%.8g, %.8g, %.8g) [%g, %g]: GPU %s t %.9g id %u, Embree %s t "
                        "%.9g id %u\n",
                        why, r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.t_min, r.t_max, g.hit ? "hit" : "miss", g.t,
                        g.id, e.hit ? "hit" : "miss", e.t, e.triangle);
    }
    return a;
}

/// Compares the GPU's any-hit answers on segments with Embree's occlusion test.
Tally compare_any(const SceneSetup& s, const std::vector<Ray>& rays, const std::vector<GpuHit>& gpu) {
    Tally a;
    for (size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        bool e = s.embree->occluded(glm::dvec3(r.o), glm::dvec3(r.d), r.t_min, r.t_max);
        ++a.rays;
        if (e == gpu[i].hit) {
            e ? ++a.hit_both : ++a.miss_both;
            continue;
        }
        // The triangle the hitting side found: the GPU reports its any hit; for Embree, its closest hit on the range.
        uint32_t tri =
            gpu[i].hit ? gpu[i].id : s.embree->intersect(glm::dvec3(r.o), glm::dvec3(r.d), r.t_min, r.t_max).triangle;
        if (tri < s.scene.triangles.size() && edge_hit(s.scene, tri, r)) ++(gpu[i].hit ? a.embree_pass : a.gpu_pass);
        else ++a.hit_miss_unexplained;
    }
    return a;
}

void print_tally(const char* what, const Tally& a) {
    std::printf(
        "    %-9s %5d rays: both hit %5d, both miss %5d, edge passes GPU %d Embree %d, hit/miss unexplained %d; ids "
        "equal %d, ties %d, unexplained %d; distance unexplained %d, max |dt| %.1f f32 units (%.2e relative)\n",
        what, a.rays, a.hit_both, a.miss_both, a.gpu_pass, a.embree_pass, a.hit_miss_unexplained, a.id_equal, a.id_tie,
        a.id_unexplained, a.distance_unexplained, a.max_distance_units, a.max_distance_rel);
}

/// The GPU traversal's own health: no stack overflow, no budget hit, and no SIMD group that lavapipe could have cut.
void expect_traversal_complete(BvhRunner& runner, const char* scene) {
    std::vector<uint32_t> c = runner.counters();
    EXPECT_EQ(c[SNELL_COUNTER_STACK_OVERFLOW], 0u) << scene;
    EXPECT_EQ(c[SNELL_COUNTER_BUDGET_HITS], 0u) << scene;
    // lavapipe counts a SIMD group of 8 lanes against one limit of 65,535 (connect_parity_test.cpp): 8 lanes at the
    // largest g_loop fit, so no traversal was cut short without the shader knowing.
    EXPECT_LT(8u * c[SNELL_COUNTER_MAX_LOOP], 65535u) << scene;
    std::printf("    largest g_loop %u\n", c[SNELL_COUNTER_MAX_LOOP]);
}

const char* const k_scenes[] = {
    "amber",
    "bumpy_sphere",
    "bumpy_sphere_sphere_light",
    "cuboctahedron",
    "cuboctahedron_sphere_light",
    "flat_slab",
    "flat_slab_sphere_light",
    "glass_mosaic",
    "glass_tile",
    "glass_tile_sphere_light",
    "index_matched_box",
    "index_matched_box_sphere_light",
    "pool",
    "pool_sphere_light",
    "pool_sun",
    "sphere_1280",
    "sphere_1280_sphere_light",
    "sphere_20480",
    "sphere_80",
    "teapot",
    "teapot_sphere_light",
};

class BvhParity : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST(BvhParityScenes, ListIsEveryCommittedScene) {
    std::vector<std::string> on_disk, listed(std::begin(k_scenes), std::end(k_scenes));
    for (const auto& e : std::filesystem::directory_iterator(std::string(SNELL_SOURCE_DIR) + "/assets"))
        if (e.path().extension() == ".glb") on_disk.push_back(e.path().stem().string());
    std::sort(on_disk.begin(), on_disk.end());
    std::sort(listed.begin(), listed.end());
    EXPECT_EQ(on_disk, listed) << "a committed scene is missing from bvh_parity_test.cpp's list (or listed but gone)";
}

TEST_P(BvhParity, GpuTraversalMatchesEmbree) {
    SNELL_PARITY_REQUIRE_VULKAN();
    std::unique_ptr<SceneSetup> s = load_setup(GetParam());
    BvhRunner runner(*test::parity_context(), s->data);
    std::vector<Ray> rays = closest_hit_rays(*s), segs = segments(*s);
    std::vector<GpuHit> gpu = runner.run(rays, false), gpu_any = runner.run(segs, true);
    // The three closest-hit families, each tallied (primary rays first: 64×64 of them).
    std::vector<Ray> primary(rays.begin(), rays.begin() + 4096), other(rays.begin() + 4096, rays.end());
    std::vector<GpuHit> gpu_primary(gpu.begin(), gpu.begin() + 4096), gpu_other(gpu.begin() + 4096, gpu.end());
    std::printf("  %s (%zu triangles, %zu BVH nodes)\n", GetParam(), s->scene.triangles.size(), s->data.bvh.size());
    Tally p = compare_closest(*s, primary, gpu_primary, true), o = compare_closest(*s, other, gpu_other, true);
    Tally any = compare_any(*s, segs, gpu_any);
    print_tally("primary", p), print_tally("random", o), print_tally("segments", any);
    expect_traversal_complete(runner, GetParam());
    Tally all = p;
    all.add(o), all.add(any);
    EXPECT_EQ(all.hit_miss_unexplained, 0) << GetParam();
    EXPECT_EQ(all.id_unexplained, 0) << GetParam();
    EXPECT_EQ(all.distance_unexplained, 0) << GetParam();
    // The explained exceptions stay rare. Measured: on flat_slab and its sphere-light twin the symmetric camera sends
    // primary rays exactly through the top quad's diagonal; the GPU's test, before its edges were widened, missed
    // both triangles there (2 GPU edge passes each: a crack, the ray reached the bottom face); now both triangles
    // are hit at the same t (4 ties), and no scene has a GPU edge pass, so one is a crack come back. A bound of 1
    // in 500 rays keeps the rest from hiding behind the rules.
    EXPECT_EQ(all.gpu_pass, 0) << GetParam() << ": a ray passed through an edge of the GPU's triangles";
    EXPECT_LE(all.gpu_pass + all.embree_pass + all.id_tie, all.rays / 500 + 2) << GetParam();
    // Not vacuous: the camera sees the object, and the random rays hit something.
    EXPECT_GE(p.hit_both, 400) << GetParam() << ": under 10% of the primary rays hit the scene";
    EXPECT_GE(o.hit_both, 1000) << GetParam();
}

// --- Negative controls: the same comparison must fail on a GPU BVH or traversal that is wrong. ---

namespace {

/// The closest-hit comparison of `rays` on Embree with `gpu_rays` traced on the GPU over `data` (a copy of the
/// scene's arrays that a control may have corrupted).
Tally closest_with(const SceneSetup& s, const gpu::GpuSceneData& data, const std::vector<Ray>& rays,
                   const std::vector<Ray>& gpu_rays) {
    BvhRunner runner(*test::parity_context(), data);
    return compare_closest(s, rays, runner.run(gpu_rays, false), false);
}

}  // namespace

TEST(BvhParityControl, CorruptedNodeBoundIsCaught) {
    SNELL_PARITY_REQUIRE_VULKAN();
    std::unique_ptr<SceneSetup> s = load_setup("teapot");
    std::vector<Ray> rays = closest_hit_rays(*s);
    // The root's left child shrunk by a quarter of its extent on every side: its triangles outside the new box
    // become invisible to the traversal (a builder or flattening bug of that size).
    gpu::GpuSceneData bad = s->data;
    GpuBvhNode& n = bad.bvh[bad.bvh[0].link.x];
    glm::vec3 lo(n.lo), hi(n.hi), q = 0.25f * (hi - lo);
    n.lo = glm::vec4(lo + q, 0.0f), n.hi = glm::vec4(hi - q, 0.0f);
    Tally a = closest_with(*s, bad, rays, rays);
    print_tally("corrupt", a);
    EXPECT_GE(a.unexplained(), a.rays / 100) << "a shrunk node bound went unnoticed";
}

TEST(BvhParityControl, PerturbedPrimitiveIdsAreCaught) {
    SNELL_PARITY_REQUIRE_VULKAN();
    // Each leaf-order triangle names the next scene triangle: often an edge neighbour on this mesh, so the tie rule
    // is tested too (it may excuse only rays that really pass through the shared edge).
    std::unique_ptr<SceneSetup> s = load_setup("bumpy_sphere");
    std::vector<Ray> rays = closest_hit_rays(*s);
    gpu::GpuSceneData bad = s->data;
    const uint32_t n = uint32_t(s->scene.triangles.size());
    for (GpuTriangle& t : bad.triangles) t.info.w = (t.info.w + 1) % n;
    Tally a = closest_with(*s, bad, rays, rays);
    print_tally("ids + 1", a);
    EXPECT_GE(a.id_unexplained, a.hit_both * 9 / 10) << "shifted primitive ids went unnoticed";
}

TEST(BvhParityControl, ShiftedRaysAreCaught) {
    SNELL_PARITY_REQUIRE_VULKAN();
    // The GPU's rays start 1e-4 of the scene's diagonal further along: every hit distance is that much shorter,
    // about ten times the distance rule's allowance at this scene's |o| + t (a few diagonals).
    std::unique_ptr<SceneSetup> s = load_setup("flat_slab");
    std::vector<Ray> rays = closest_hit_rays(*s), shifted = rays;
    for (Ray& r : shifted) r.o += float(1e-4 * s->data.scale) * r.d;
    Tally a = closest_with(*s, s->data, rays, shifted);
    print_tally("shifted", a);
    EXPECT_GE(a.distance_unexplained, a.hit_both * 9 / 10) << "hit distances off by 1e-4 of the scene went unnoticed";
}

INSTANTIATE_TEST_SUITE_P(EveryCommittedScene, BvhParity, ::testing::ValuesIn(k_scenes),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

}  // namespace snell
