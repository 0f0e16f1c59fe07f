// The Vulkan compute renderer: progressive accumulation of transport.md on lavapipe or any GPU. Each dispatch adds
// one eye sample (or a chunk of its volume strata) for a range of pixels, sized to take tens of milliseconds; the
// accumulation API (reset, add samples, read mean/variance) is what the viewer drives.
#pragma once

#include "gpu/vk_context.h"
#include "scene/scene.h"
#include "settings/render_settings.h"

#include <atomic>
#include <memory>
#include <vector>

namespace snell::gpu {

/// GPU counters of the samples accumulated since the last reset.
struct GpuCounters {
    uint32_t max_loop = 0;         ///< largest loop count of any invocation (lavapipe's budget is 65 535)
    uint32_t max_group_loop = 0;   ///< largest loop count of any SIMD group (on lavapipe, where the budget is its)
    uint32_t loop_undercount = 0;  ///< SNELL_LOOP_AUDIT=1: most the driver counted beyond a group's count (must be 0)
    uint32_t budget_hits = 0;      ///< invocations that stopped themselves at SNELL_LOOP_BUDGET (roots lost, reported)
    uint32_t truncated = 0;        ///< invocations lavapipe cut short silently (the end probe failed; must be 0)
    uint64_t receivers = 0;
    uint64_t visible = 0;
    uint64_t leaks = 0;
    uint64_t stack_overflows = 0;
    uint64_t nodes = 0;      ///< position–normal tree nodes tested (SolverStats::nodes_visited)
    uint64_t triangles = 0;  ///< boundary triangles tested (SolverStats::triangles_tested)
    uint64_t root_overflows =
        0;                     ///< roots a receiver's full list (SNELL_MAX_CONNECTIONS) could not take (lost, reported)
    uint64_t pieces = 0;       ///< integrate: half pieces traced
    uint64_t piece_nodes = 0;  ///< integrate: nodes on them beyond the anchors
    uint64_t pieces_cut = 0;   ///< integrate: half pieces cut by the node cap or the loop budget (a small loss)
    uint64_t ghost_roots = 0;  ///< f32 roots the f64 confirmation rejected (triangle_solve.glsl's confirm_root)
};

class GpuRenderer {
public:
    /// Builds the scene data, uploads it and creates the pipeline specialised for this scene and method.
    /// Throws snell::Error when no usable device exists (the message suggests --backend cpu).
    GpuRenderer(const Scene& scene, const RenderSettings& settings, const ContextOptions& context = {});
    /// Same, on a context the caller owns (the viewer shares one device between renderers and the swapchain).
    GpuRenderer(Context& context, const Scene& scene, const RenderSettings& settings);
    ~GpuRenderer();

    /// Starts a new accumulation (after a camera, light or parameter change).
    void reset();
    /// Adds `n` samples per pixel. Returns false if interrupted by `cancel` (the partial sample is discarded).
    bool add_samples(uint32_t n, const std::atomic<bool>* cancel = nullptr);
    uint32_t samples() const;
    /// Works for about `seconds` (at least one dispatch), continuing the pass in progress across calls; returns
    /// the number of passes completed. Pixels of an unfinished pass already hold one more sample (the mean is
    /// per pixel, so a displayed image is always consistent).
    uint32_t work_for(double seconds);
    /// The image rows that hold a sample of the current accumulation: every row once a pass has completed, else the
    /// rows the first pass has finished so far (pass-order row k is image row (k·S) mod H, layouts.h); a row the
    /// pass has only partly covered is not among them. The viewer shows nothing else (app/viewer/display_rows.h).
    std::vector<uint32_t> finished_rows() const;
    /// Changes the image size (new accumulation buffers) and restarts.
    void resize(int width, int height);
    /// The per-pixel mean buffer (vec4: rgb mean, w sample count), for the viewer's tone-mapping pass.
    const class Buffer& mean_buffer() const;
    int width() const;
    int height() const;
    Image read_mean();
    Image read_variance();
    GpuCounters read_counters();

    /// A whole render of settings.spp samples with progress, cancellation and the time limit.
    RenderResult render(const ProgressFn& progress = {}, const std::atomic<bool>* cancel = nullptr);

    /// Re-uploads lights and media from `scene` (same topology) and restarts the accumulation.
    void update_scene(const Scene& scene);
    /// Changes the method (rebuilds the specialised pipeline) and restarts the accumulation.
    void set_method(Method method);

    Context& context();
    std::string device_name() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace snell::gpu
