// The CPU reference renderer's driver: set-up (Embree scene, trees, analysis) and passes of one sample per pixel
// spread over worker threads by an atomic tile counter. Each (pixel, sample) has its own RNG stream, so the image
// does not depend on the thread count or the tile order.
#include "cpu/cpu_renderer.h"

#include "core/error.h"
#include "core/math.h"
#include "cpu/transport.h"
#include "cpu/volume_choice.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace snell::cpu {

struct CpuRenderer::Impl {
    TransportContext ctx;
};

CpuRenderer::CpuRenderer(const Scene& scene, const RenderSettings& settings) : m_impl(std::make_unique<Impl>()) {
    TransportContext& c = m_impl->ctx;
    c.scene = &scene;
    c.settings = settings;
    c.analysis = analyze_scene(scene);
    if (std::string why = settings_problem(scene, settings, Backend::cpu); !why.empty()) throw Error(why);
    Bounds3 b = triangle_bounds(scene, 0, uint32_t(scene.triangles.size()));
    // Rays spawn this far from surfaces: 1e-5 of the scene size is ~100 float ulps of the coordinates, enough to
    // clear self-intersection in Embree's single precision and far below any feature of the assets.
    c.ray_eps = 1e-5 * std::max(b.diagonal(), 1e-12);
    c.embree = std::make_unique<EmbreeScene>(scene);
    c.panes = c.analysis.pane_triangles > 0;
    c.geometric_normal.resize(scene.triangles.size());
    for (uint32_t t = 0; t < scene.triangles.size(); ++t) c.geometric_normal[t] = triangle_geometric_normal(scene, t);
    for (uint32_t i = 0; i < scene.boundaries.size(); ++i) {
        c.meshes.push_back(solver::build_boundary_mesh(scene, i));
        const BoundaryAnalysis& ba = c.analysis.boundaries[i];
        c.inner_visibility.push_back(!ba.convex || ba.occluder_triangles > 0);
    }
    if (settings.volume_estimator == VolumeEstimator::automatic) resolve_volume_estimator_by_pilot();
}

CpuRenderer::~CpuRenderer() = default;

const RenderSettings& CpuRenderer::settings() const { return m_impl->ctx.settings; }

unsigned CpuRenderer::thread_count() const {
    const RenderSettings& rs = m_impl->ctx.settings;
    return rs.threads ? rs.threads : std::max(1u, std::thread::hardware_concurrency());
}

std::string CpuRenderer::device_name() const {
    return "cpu (Embree 3, " + std::to_string(thread_count()) + " threads)";
}

void CpuRenderer::resolve_volume_estimator_by_pilot() {
    RenderSettings& rs = m_impl->ctx.settings;
    const RenderSettings given = rs;
    VolumeEstimatorChoice choice;
    choice.automatic = true;
    if (given.method == Method::walter) {
        // A small render of the same view with the integrating estimator, to count how its pieces end.
        rs.volume_estimator = VolumeEstimator::integrate;
        rs.width = k_volume_pilot_width;
        rs.height =
            std::max(1, int(std::lround(double(k_volume_pilot_width) * given.height / std::max(1, given.width))));
        rs.spp = 1;
        rs.seed = k_volume_pilot_seed;
        rs.sampler = Sampler::sobol;
        rs.time_limit = 0.0;
        rs.snapshots.clear();
        rs.curve_search = false;  // the rule counts the ends of the pieces the anchors find (its calibration)
        RenderResult pilot = render();
        const uint64_t* ends = pilot.stats.solver.piece_ends;
        choice.piece_ends = ends[0] + ends[1] + ends[2] + ends[3];
        choice.fold_ends = ends[uint32_t(solver::PieceEnd::vanished)];
        choice.seconds = pilot.seconds;
    }
    rs = given;
    rs.volume_estimator = given.method == Method::walter ? volume_estimator_for(choice) : VolumeEstimator::sample;
    rs.volume_choice = choice;
}

glm::dvec3 CpuRenderer::sample(int x, int y, uint32_t s, RenderStats& stats) const {
    const TransportContext& c = m_impl->ctx;
    const RenderSettings& rs = c.settings;
    Rng rng(uint32_t(y) * uint32_t(rs.width) + uint32_t(x), s, rs.seed, rs.sampler);
    double fx = (x + rng.next_double()) / rs.width, fy = (y + rng.next_double()) / rs.height;
    Scratch scratch;
    return trace_eye_sample(c, rng, fx, fy, double(rs.width) / rs.height, scratch, stats);
}

RenderResult CpuRenderer::render(const ProgressFn& progress, const std::atomic<bool>* cancel) {
    const TransportContext& c = m_impl->ctx;
    const RenderSettings& rs = c.settings;
    const int w = rs.width, h = rs.height;
    const size_t n = size_t(w) * size_t(h);
    std::vector<glm::dvec3> sum(n, glm::dvec3(0.0)), sum_sq(n, glm::dvec3(0.0));
    const unsigned threads = thread_count();
    const int tile = 16;
    const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile, tiles = tiles_x * tiles_y;

    RenderResult result;
    result.device = device_name();
    std::vector<RenderStats> thread_stats(threads);
    auto start = std::chrono::steady_clock::now();
    uint32_t done = 0;
    for (uint32_t pass = 0; pass < rs.spp; ++pass) {
        std::atomic<int> next{0};
        std::vector<glm::dvec3> values(n);
        auto worker = [&](unsigned id) {
            Scratch scratch;
            RenderStats& st = thread_stats[id];
            for (int t = next++; t < tiles; t = next++) {
                if (cancel && cancel->load()) return;
                int tx = t % tiles_x, ty = t / tiles_x;
                for (int y = ty * tile; y < std::min(h, (ty + 1) * tile); ++y)
                    for (int x = tx * tile; x < std::min(w, (tx + 1) * tile); ++x) {
                        Rng rng(uint32_t(y) * uint32_t(w) + uint32_t(x), pass, rs.seed, rs.sampler);
                        double fx = (x + rng.next_double()) / w, fy = (y + rng.next_double()) / h;
                        glm::dvec3 v = trace_eye_sample(c, rng, fx, fy, double(w) / h, scratch, st);
                        if (!all_finite(v)) v = glm::dvec3(0.0);  // never poison a pixel; counted as a leak
                        values[size_t(y) * size_t(w) + size_t(x)] = v;
                    }
            }
        };
        std::vector<std::thread> pool;
        for (unsigned i = 1; i < threads; ++i) pool.emplace_back(worker, i);
        worker(0);
        for (auto& th : pool) th.join();
        if (cancel && cancel->load()) {
            result.interrupted = true;
            break;  // the partial pass is discarded: every pixel keeps exactly `done` samples
        }
        for (size_t i = 0; i < n; ++i) sum[i] += values[i], sum_sq[i] += values[i] * values[i];
        ++done;
        double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (std::find(rs.snapshots.begin(), rs.snapshots.end(), done) != rs.snapshots.end()) {
            Image snap(w, h);
            for (size_t i = 0; i < n; ++i)
                for (int k = 0; k < 3; ++k) snap.rgb[3 * i + size_t(k)] = float(sum[i][k] / done);
            result.snapshot_spp.push_back(done);
            result.snapshot_seconds.push_back(elapsed);
            result.snapshot_means.push_back(std::move(snap));
        }
        if (progress) progress(double(done) / rs.spp, done);
        if (rs.time_limit > 0 && elapsed >= rs.time_limit && done < rs.spp) {
            result.time_limited = true;
            break;
        }
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.spp = done;
    result.mean = Image(w, h);
    result.variance = Image(w, h);
    for (size_t i = 0; i < n && done > 0; ++i) {
        glm::dvec3 mean = sum[i] / double(done);
        // Variance of the mean: the unbiased sample variance over samples, divided by the sample count.
        glm::dvec3 var =
            done > 1
                ? glm::max(glm::dvec3(0.0), (sum_sq[i] - double(done) * mean * mean) / double(done - 1)) / double(done)
                : glm::dvec3(0.0);
        for (int k = 0; k < 3; ++k)
            result.mean.rgb[3 * i + size_t(k)] = float(mean[k]), result.variance.rgb[3 * i + size_t(k)] = float(var[k]);
    }
    for (const RenderStats& st : thread_stats) result.stats.merge(st);
    return result;
}

}  // namespace snell::cpu
