// The Vulkan renderer's host side: scene upload, the pipeline specialised for the scene, and the dispatch loop.
#include "gpu/gpu_renderer.h"

#include "core/error.h"
#include "gpu/gpu_scene.h"
#include "gpu/solver_data.h"
#include "gpu/vk_resources.h"
#include "solver/scene_analysis.h"
#include "spirv/render.h"
#include "spirv/render_f64.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <string>

namespace snell::gpu {

namespace {

template <typename T> Buffer make_buffer(Context& ctx, const std::vector<T>& v) {
    Buffer b(ctx, std::max<size_t>(v.size() * sizeof(T), 16));
    b.upload(v);
    return b;
}

}  // namespace

struct GpuRenderer::Impl {
    const Scene* scene = nullptr;
    RenderSettings settings;
    std::unique_ptr<Context> owned;
    Context* ctx = nullptr;
    std::vector<solver::BoundaryMesh> meshes;
    GpuSceneData data;
    Buffer frame, bvh, tris, normals, materials, media, lights, pn, solver_tris, mean, m2, partial, counters;
    std::unique_ptr<ComputePipeline> pipeline;
    uint32_t samples = 0;
    uint32_t pixels_per_dispatch = 4096;  ///< pixels of the last step before the end of the pass cut it short
    double seconds_per_pixel = 0;         ///< the last step's wall time per pixel, all strata (0: not measured)
    bool fresh = true;                    ///< the next pass resets the accumulators
    uint32_t pass_first = 0;              ///< next pixel of the pass in progress (work_for)

    uint32_t pixel_count() const { return uint32_t(settings.width) * uint32_t(settings.height); }

    void upload_frame() {
        GpuFrame f{};
        const Camera& c = scene->camera;
        glm::dvec3 right = c.right();
        double eps = 1e-5 * std::max(data.scale, 1e-12);  // the CPU reference's ray epsilon (cpu_renderer.cpp)
        f.camera_position = glm::vec4(glm::vec3(c.position), float(c.znear));
        f.camera_forward = glm::vec4(glm::vec3(c.forward), float(std::tan(0.5 * c.yfov)));
        f.camera_right = glm::vec4(glm::vec3(right), float(double(settings.width) / settings.height));
        f.camera_up = glm::vec4(glm::vec3(c.up), 0.0f);
        f.size = glm::uvec4(uint32_t(settings.width), uint32_t(settings.height), uint32_t(scene->lights.size()),
                            uint32_t(scene->media.size()));
        f.params = glm::uvec4(settings.seed, settings.max_specular_depth, strata_per_sample(),
                              uint32_t(scene->triangles.size()));
        f.options =
            glm::vec4(float(settings.solver.d_eff_min), settings.solver.cull_spot ? 1.0f : 0.0f, float(eps), 0.0f);
        frame.upload(&f, sizeof f);
    }

    /// Roots are confirmed in f64: the device has shaderFloat64 and SNELL_GPU_F64 is not 0 (the f32-only ablation).
    bool f64_confirmation() const {
        const char* env = std::getenv("SNELL_GPU_F64");
        return ctx->float64_enabled() && !(env && std::string(env) == "0");
    }

    /// The loop budget is the SIMD group's (render.comp, k_group_loop_budget): on a CPU device, i.e. lavapipe, whose
    /// loop limit counts a group of 8 invocations' passes; SNELL_GROUP_LOOP_BUDGET=0 turns it off (the ablation that
    /// shows what it prevents: truncated invocations).
    bool group_loop_budget() const {
        const char* env = std::getenv("SNELL_GROUP_LOOP_BUDGET");
        return ctx->properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU && !(env && std::string(env) == "0");
    }

    /// SNELL_LOOP_AUDIT=1 (tests): render.comp measures what the driver's loop limit counted for each SIMD group
    /// against the group's own count (GpuCounters::loop_undercount); costs up to 65 535 empty passes per group.
    bool loop_audit() const {
        const char* env = std::getenv("SNELL_LOOP_AUDIT");
        return group_loop_budget() && env && std::string(env) == "1";
    }

    /// The slots M of GpuDispatch::work.w: each anchor's roots spread over M dispatches per chunk of anchors
    /// (lib/transport.glsl root_in_dispatch). 3 where shading-normal pieces are integrated, whose SIMD groups reach
    /// lavapipe's budget at one anchor per dispatch: bumpy_sphere_sphere_light 48², 2 spp, seed 2 has 238 budget hits
    /// and a mean 0.29% low with 1 slot, 101 and 0.04% low with 2, 64 with 3 and the mean of 4 and 6 slots (57 hits
    /// left: single pieces), 1.25x the time of 1 slot there and 1.45x at 4 spp, seed 1 (docs/benchmarks.md §5.1);
    /// SNELL_GPU_ROOT_SLOTS (1–8, within SNELL_DISPATCH_SLOT_MASK) overrides it.
    uint32_t root_slots() const {
        if (const char* env = std::getenv("SNELL_GPU_ROOT_SLOTS")) {
            const int v = std::atoi(env);
            if (v >= 1 && v <= 8) return uint32_t(v);
        }
        return integrating() && shading_boundaries() ? 3u : 1u;
    }

    /// walter's `integrate` inside media (anchors and their pieces) rather than point samples.
    bool integrating() const {
        return settings.method == Method::walter && settings.volume_estimator == VolumeEstimator::integrate;
    }
    /// Some medium's boundary has shading-normal triangles (whose pieces the 2-D solver follows).
    bool shading_boundaries() const {
        for (const GpuMedium& g : data.media)
            if (g.range.w & SNELL_MEDIUM_HAS_SHADING) return true;
        return false;
    }
    /// K of GpuFrame::params.z: the anchors per segment (integrate) or the distance samples (otherwise).
    uint32_t strata_per_sample() const {
        return std::max(1u, integrating() ? settings.anchors : settings.volume_samples);
    }

    void build_pipeline() {
        const SceneAnalysis& a = data.analysis;
        bool sphere = false;
        for (const Light& l : scene->lights) sphere |= l.radius > 0;
        // The solver's switches (shading, flat, index matched with the f32 ε_η) come from its data; the rest from
        // the scene analysis. A feature the scene lacks is compiled out of the pipeline.
        std::vector<SpecConstant> spec = solver_spec_constants(build_solver_data(*scene, meshes));
        spec.push_back({SNELL_SPEC_METHOD, uint32_t(settings.method)});
        spec.push_back({SNELL_SPEC_SAMPLER, uint32_t(settings.sampler)});
        spec.push_back({SNELL_SPEC_SPLIT_DEPTH, settings.split_depth});
        spec.push_back({SNELL_SPEC_VOLUME_ESTIMATOR, integrating() ? SNELL_VOLUME_INTEGRATE : SNELL_VOLUME_SAMPLE});
        spec.push_back({SNELL_SPEC_INNER_VISIBILITY, a.needs_inner_visibility ? 1u : 0u});
        spec.push_back({SNELL_SPEC_SPHERE_LIGHTS, sphere ? 1u : 0u});
        // A pane's diffuse base is lit like an opaque surface outside media.
        spec.push_back({SNELL_SPEC_OPAQUE_OUTSIDE, a.opaque_outside || a.pane_triangles ? 1u : 0u});
        spec.push_back({SNELL_SPEC_THIN_PANES, a.pane_triangles ? 1u : 0u});
        spec.push_back({SNELL_SPEC_GROUP_LOOP_BUDGET, group_loop_budget() ? 1u : 0u});
        spec.push_back({SNELL_SPEC_LOOP_AUDIT, loop_audit() ? 1u : 0u});
        spec.push_back({SNELL_SPEC_OPAQUE_INSIDE, a.opaque_inside ? 1u : 0u});
        // render_f64 confirms every f32 root in f64 (triangle_solve.glsl's confirm_root: no ghost roots past folds);
        // a device without shaderFloat64 gets the f32-only render pipeline.
        const bool f64 = f64_confirmation();
        const uint32_t* code = f64 ? spirv::render_f64.data : spirv::render.data;
        const size_t words = f64 ? spirv::render_f64.size : spirv::render.size;
        pipeline = std::make_unique<ComputePipeline>(*ctx, code, words, SNELL_BINDING_COUNT,
                                                     uint32_t(sizeof(GpuDispatch)), spec);
        bind_buffers();
        warm_up();
    }

    /// Every buffer at its SNELL_BINDING_* (shared/layouts.h), whatever order they are listed in here.
    void bind_buffers() {
        std::vector<const Buffer*> at(SNELL_BINDING_COUNT, nullptr);
        at[SNELL_BINDING_FRAME] = &frame, at[SNELL_BINDING_BVH] = &bvh, at[SNELL_BINDING_TRIANGLES] = &tris;
        at[SNELL_BINDING_NORMALS] = &normals, at[SNELL_BINDING_MATERIALS] = &materials,
        at[SNELL_BINDING_MEDIA] = &media;
        at[SNELL_BINDING_LIGHTS] = &lights, at[SNELL_BINDING_PN_NODES] = &pn;
        at[SNELL_BINDING_SOLVER_TRIANGLES] = &solver_tris, at[SNELL_BINDING_ACCUM_MEAN] = &mean;
        at[SNELL_BINDING_ACCUM_M2] = &m2, at[SNELL_BINDING_PARTIAL] = &partial, at[SNELL_BINDING_COUNTERS] = &counters;
        for (uint32_t b = 0; b < SNELL_BINDING_COUNT; ++b)
            if (!at[b]) throw Error("internal: render pipeline binding " + std::to_string(b) + " has no buffer");
        pipeline->bind(at);
    }

    /// The pass order's row stride (layouts.h, GpuDispatch::strata.w): the integer nearest H/φ that is coprime to H,
    /// so consecutive rows of the pass lie far apart and every row is visited once per pass.
    static uint32_t row_stride(uint32_t height) {
        if (height <= 2) return 1;
        uint32_t s = std::max(1u, uint32_t(std::lround(double(height) * 0.6180339887498949)));
        while (std::gcd(s, height) != 1) ++s;
        return s % height;
    }

    /// One dispatch in which every invocation returns at once, waited for without the context's timeout: lavapipe
    /// compiles a pipeline at its first dispatch (20 s for the integrate pipeline on a loaded 2-core machine, more
    /// when two processes compile at once), which is not the device hanging.
    void warm_up() {
        GpuDispatch d{};
        d.work = glm::uvec4(0u, 0u, 0u, 0u);  // pixel count 0: main() returns before touching any buffer
        d.strata = glm::uvec4(0u, 1u, 1u, 1u);
        ctx->run_commands([&](VkCommandBuffer cb) { pipeline->record(cb, &d, 1); }, UINT64_MAX);
    }

    /// One dispatch; returns its wall time in seconds.
    double dispatch(uint32_t sample, uint32_t first, uint32_t count, uint32_t stratum_first, uint32_t strata,
                    uint32_t slot, uint32_t slots, bool last, bool reset) {
        GpuDispatch d{};
        d.work = glm::uvec4(sample, first, count,
                            (reset ? SNELL_DISPATCH_RESET : 0u) | (slots << SNELL_DISPATCH_SLOTS_SHIFT) |
                                (slot << SNELL_DISPATCH_SLOT_SHIFT));
        d.strata = glm::uvec4(stratum_first, strata, last ? 1u : 0u, row_stride(uint32_t(settings.height)));
        auto t0 = std::chrono::steady_clock::now();
        ctx->run_commands([&](VkCommandBuffer cb) {
            pipeline->record(cb, &d, (count + 63) / 64);
            compute_barrier(cb);
        });
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    /// Dispatches the next pixel range of the pass in progress (all its strata), sized to take about `target`
    /// seconds; true when the pass completed.
    bool step(double target) {
        const uint32_t n = pixel_count();
        const uint32_t K = strata_per_sample();
        // A few strata per dispatch keep every invocation far below lavapipe's loop budget (docs/platform.md). With
        // integrate the anchors of a segment share a dispatch on flat boundaries (measured: 21 000 loop iterations at
        // most for four anchors on the cuboctahedron, 22% faster than one per dispatch), one per dispatch where
        // shading-normal pieces are long (44 nodes per half piece on the bumpy sphere).
        const uint32_t chunk = std::min(K, integrating() && shading_boundaries() ? 1u : 4u);
        // Size this step so that all its strata together take about `target`, from the cost per pixel the last
        // step measured, growing at most 2x per step: the cost per pixel differs by 100x between empty rows and the
        // medium (the row stride of the pass order spreads each step over the image, the cap guards what is left).
        if (seconds_per_pixel > 0)
            pixels_per_dispatch =
                uint32_t(std::clamp(target / seconds_per_pixel, 64.0, std::max(64.0, 2.0 * pixels_per_dispatch)));
        pixels_per_dispatch = std::min(std::max(64u, (pixels_per_dispatch + 63) / 64 * 64), n);
        uint32_t count = std::min(pixels_per_dispatch, n - pass_first);
        double seconds = 0;
        const uint32_t slots = root_slots();
        for (uint32_t s0 = 0; s0 < K; s0 += chunk) {
            uint32_t strata = std::min(chunk, K - s0);
            for (uint32_t j = 0; j < slots; ++j)
                seconds += dispatch(samples, pass_first, count, s0, strata, j, slots,
                                    s0 + strata >= K && j + 1 == slots, fresh);
        }
        seconds_per_pixel = seconds / std::max(1u, count);
        pass_first += count;
        if (pass_first < n) return false;
        pass_first = 0;
        fresh = false;
        ++samples;
        return true;
    }

    /// One eye sample for every pixel (finishing the pass in progress).
    bool pass(const std::atomic<bool>* cancel) {
        for (;;) {
            if (cancel && cancel->load()) return false;
            // Headless: dispatches of ~0.2 s (a small dispatch costs lavapipe ~20% in fixed overhead and idle
            // cores at its tail); Ctrl-C is still answered within a fraction of a second, well inside any GPU watchdog.
            if (step(0.2)) return true;
        }
    }

    void allocate_images() {
        size_t pixels = size_t(settings.width) * size_t(settings.height);
        mean = Buffer(*ctx, pixels * sizeof(glm::vec4));
        m2 = Buffer(*ctx, pixels * sizeof(glm::vec4));
        partial = Buffer(*ctx, pixels * sizeof(glm::vec4));
    }

    void init(const Scene& s, const RenderSettings& rs) {
        scene = &s;
        settings = rs;
        if (std::string why = settings_problem(s, rs, Backend::vulkan); !why.empty()) throw Error(why);
        settings.curve_search = false;  // the CPU's alone (docs/volume_estimator.md): reported as not run
        for (uint32_t i = 0; i < s.boundaries.size(); ++i) meshes.push_back(solver::build_boundary_mesh(s, i));
        data = build_gpu_scene(s, meshes);
        Context& c = *ctx;
        frame = Buffer(c, sizeof(GpuFrame));
        bvh = make_buffer(c, data.bvh);
        tris = make_buffer(c, data.triangles);
        normals = make_buffer(c, data.normals);
        materials = make_buffer(c, data.materials);
        media = make_buffer(c, data.media);
        lights = make_buffer(c, data.lights);
        pn = make_buffer(c, data.pn_nodes);
        solver_tris = make_buffer(c, data.solver_triangles);
        counters = Buffer(c, SNELL_COUNTER_COUNT * sizeof(uint32_t));
        allocate_images();
        upload_frame();
        build_pipeline();
    }
};

GpuRenderer::GpuRenderer(const Scene& scene, const RenderSettings& settings, const ContextOptions& context)
    : m_impl(std::make_unique<Impl>()) {
    m_impl->owned = std::make_unique<Context>(context);
    m_impl->ctx = m_impl->owned.get();
    m_impl->init(scene, settings);
    reset();
}

GpuRenderer::GpuRenderer(Context& context, const Scene& scene, const RenderSettings& settings)
    : m_impl(std::make_unique<Impl>()) {
    m_impl->ctx = &context;
    m_impl->init(scene, settings);
    reset();
}

GpuRenderer::~GpuRenderer() = default;

void GpuRenderer::reset() {
    m_impl->samples = 0;
    m_impl->fresh = true;
    m_impl->pass_first = 0;
    m_impl->counters.fill_zero();
}

uint32_t GpuRenderer::work_for(double seconds) {
    auto start = std::chrono::steady_clock::now();
    uint32_t done = 0;
    double left = seconds;
    do {
        // Interactive: each dispatch sized to what is left of the budget, at most 30 ms, so that a frame ends near
        // its budget instead of one dispatch past it (at least one dispatch, of at least 5 ms, per call).
        if (m_impl->step(std::clamp(left, 0.005, 0.03))) ++done;
        left = seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } while (left > 0.005);
    return done;
}

std::vector<uint32_t> GpuRenderer::finished_rows() const {
    const Impl& m = *m_impl;
    const uint32_t height = uint32_t(m.settings.height), width = uint32_t(m.settings.width);
    std::vector<uint32_t> rows;
    // Pass positions [0, pass_first) are done; the first pass resets every pixel it reaches, so before it
    // completes only the rows it has wholly covered hold this accumulation's samples.
    const uint32_t count = m.samples > 0 ? height : std::min(height, m.pass_first / width);
    const uint32_t stride = Impl::row_stride(height);
    rows.reserve(count);
    for (uint32_t k = 0; k < count; ++k) rows.push_back(m.samples > 0 ? k : uint32_t((uint64_t(k) * stride) % height));
    return rows;
}

void GpuRenderer::resize(int width, int height) {
    Impl& m = *m_impl;
    if (width == m.settings.width && height == m.settings.height) return;
    m.settings.width = std::max(1, width);
    m.settings.height = std::max(1, height);
    vkDeviceWaitIdle(m.ctx->device());
    m.allocate_images();
    m.bind_buffers();
    m.upload_frame();
    reset();
}

const Buffer& GpuRenderer::mean_buffer() const { return m_impl->mean; }
int GpuRenderer::width() const { return m_impl->settings.width; }
int GpuRenderer::height() const { return m_impl->settings.height; }

bool GpuRenderer::add_samples(uint32_t n, const std::atomic<bool>* cancel) {
    for (uint32_t i = 0; i < n; ++i)
        if (!m_impl->pass(cancel)) return false;
    return true;
}

uint32_t GpuRenderer::samples() const { return m_impl->samples; }

Image GpuRenderer::read_mean() {
    Impl& m = *m_impl;
    std::vector<glm::vec4> v(m.pixel_count());
    m.mean.download(v.data(), v.size() * sizeof(glm::vec4));
    Image img(m.settings.width, m.settings.height);
    for (size_t i = 0; i < v.size(); ++i)
        img.set(int(i % size_t(m.settings.width)), int(i / size_t(m.settings.width)),
                m.samples ? glm::vec3(v[i]) : glm::vec3(0.0f));
    return img;
}

Image GpuRenderer::read_variance() {
    Impl& m = *m_impl;
    std::vector<glm::vec4> v(m.pixel_count());
    m.m2.download(v.data(), v.size() * sizeof(glm::vec4));
    Image img(m.settings.width, m.settings.height);
    const double n = m.samples;
    for (size_t i = 0; i < v.size(); ++i) {
        // Variance of the mean: M2/(n − 1) is the sample variance, divided by n samples.
        glm::vec3 var = n > 1 ? glm::max(glm::vec3(0.0f), glm::vec3(v[i]) / float((n - 1) * n)) : glm::vec3(0.0f);
        img.set(int(i % size_t(m.settings.width)), int(i / size_t(m.settings.width)), var);
    }
    return img;
}

GpuCounters GpuRenderer::read_counters() {
    uint32_t raw[SNELL_COUNTER_COUNT];
    m_impl->counters.download(raw, sizeof raw);
    GpuCounters c;
    c.max_loop = raw[SNELL_COUNTER_MAX_LOOP];
    c.max_group_loop = raw[SNELL_COUNTER_MAX_GROUP_LOOP];
    c.loop_undercount = raw[SNELL_COUNTER_LOOP_UNDERCOUNT];
    c.budget_hits = raw[SNELL_COUNTER_BUDGET_HITS];
    c.truncated = raw[SNELL_COUNTER_TRUNCATED];
    c.receivers = raw[SNELL_COUNTER_RECEIVERS];
    c.visible = raw[SNELL_COUNTER_VISIBLE];
    c.leaks = raw[SNELL_COUNTER_LEAKS];
    c.stack_overflows = raw[SNELL_COUNTER_STACK_OVERFLOW];
    c.nodes = raw[SNELL_COUNTER_NODES];
    c.triangles = raw[SNELL_COUNTER_TRIANGLES];
    c.root_overflows = raw[SNELL_COUNTER_ROOT_OVERFLOW];
    c.pieces = raw[SNELL_COUNTER_PIECES];
    c.piece_nodes = raw[SNELL_COUNTER_PIECE_NODES];
    c.pieces_cut = raw[SNELL_COUNTER_PIECE_CUT];
    c.ghost_roots = raw[SNELL_COUNTER_GHOSTS];
    return c;
}

RenderResult GpuRenderer::render(const ProgressFn& progress, const std::atomic<bool>* cancel) {
    Impl& m = *m_impl;
    reset();
    RenderResult r;
    r.device = device_name();
    auto start = std::chrono::steady_clock::now();
    double excluded = 0;
    for (uint32_t s = 0; s < m.settings.spp; ++s) {
        if (!m.pass(cancel)) {
            r.interrupted = true;
            break;
        }
        double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - excluded;
        if (std::find(m.settings.snapshots.begin(), m.settings.snapshots.end(), m.samples) !=
            m.settings.snapshots.end()) {
            auto t0 = std::chrono::steady_clock::now();
            r.snapshot_spp.push_back(m.samples);
            r.snapshot_seconds.push_back(elapsed);
            r.snapshot_means.push_back(read_mean());
            excluded += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                            .count();  // readback is not rendering
        }
        if (progress) progress(double(m.samples) / m.settings.spp, m.samples);
        if (m.settings.time_limit > 0 && elapsed >= m.settings.time_limit && m.samples < m.settings.spp) {
            r.time_limited = true;
            break;
        }
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - excluded;
    r.spp = m.samples;
    r.mean = read_mean();
    r.variance = read_variance();
    GpuCounters c = read_counters();
    r.stats.eye_samples = uint64_t(r.spp) * m.pixel_count();
    r.stats.receivers = c.receivers;
    r.stats.connections_visible = c.visible;
    r.stats.path_leaks = c.leaks;
    r.stats.solver.stack_overflows = c.stack_overflows;
    r.stats.solver.nodes_visited = c.nodes;
    r.stats.solver.triangles_tested = c.triangles;
    r.stats.solver.root_overflows = c.root_overflows;
    r.stats.solver.pieces_traced = c.pieces;
    r.stats.solver.piece_nodes = c.piece_nodes;
    r.stats.solver.piece_ends[3] = c.pieces_cut;  // PieceEnd::budget
    r.gpu_max_loop = c.max_loop;
    r.gpu_max_group_loop = c.max_group_loop;
    r.gpu_loop_undercount = c.loop_undercount;
    r.gpu_budget_hits = c.budget_hits;
    r.gpu_truncated = c.truncated;
    r.gpu_ghost_roots = c.ghost_roots;
    r.gpu_f64_confirmation = m.f64_confirmation();
    return r;
}

void GpuRenderer::update_scene(const Scene& scene) {
    Impl& m = *m_impl;
    auto sphere_lights = [](const Scene& s) {
        for (const Light& l : s.lights)
            if (l.radius > 0) return true;
        return false;
    };
    bool rebuild = sphere_lights(scene) != sphere_lights(*m.scene);
    m.scene = &scene;
    // η changes the solver's data (index matching, the culls' limits), σ and g only the media.
    for (size_t i = 0; i < m.meshes.size() && i < scene.media.size(); ++i)
        m.meshes[i].eta = scene.media[m.meshes[i].boundary].eta();
    build_solver_data(scene, m.data.analysis, m.meshes, m.data.pn_nodes, m.data.solver_triangles, m.data.media);
    update_gpu_lights_and_media(scene, m.data);
    m.lights.upload(m.data.lights);
    m.media.upload(m.data.media);
    m.upload_frame();
    if (rebuild) m.build_pipeline();
    reset();
}

void GpuRenderer::set_method(Method method) {
    Impl& m = *m_impl;
    if (method == m.settings.method) return;
    m.settings.method = method;
    m.build_pipeline();
    reset();
}

Context& GpuRenderer::context() { return *m_impl->ctx; }

std::string GpuRenderer::device_name() const {
    const DeviceInfo& d = m_impl->ctx->info();
    return "vulkan: " + d.name + (d.software() ? " (software)" : "");
}

}  // namespace snell::gpu
