// Names of the render methods, estimators and backends, merging of render counters, and the one settings check.
#include "settings/render_settings.h"

#include "core/error.h"
#include "solver/scene_analysis.h"
#include "shared/layouts.h"

namespace snell {

// The literal of a layouts.h macro, as written there ("0.25", not std::to_string's "0.250000").
#define SNELL_STR_LITERAL(x) #x
#define SNELL_STR(x) SNELL_STR_LITERAL(x)

Method parse_method(const std::string& name) {
    if (name == "walter") return Method::walter;
    if (name == "naive") return Method::naive;
    if (name == "pathtrace") return Method::pathtrace;
    throw Error("unknown method '" + name + "' (expected walter, naive or pathtrace)");
}

const char* method_name(Method m) {
    switch (m) {
    case Method::walter: return "walter";
    case Method::naive: return "naive";
    case Method::pathtrace: return "pathtrace";
    }
    return "?";
}

VolumeEstimator parse_volume_estimator(const std::string& name) {
    if (name == "integrate") return VolumeEstimator::integrate;
    if (name == "sample") return VolumeEstimator::sample;
    if (name == "auto") return VolumeEstimator::automatic;
    throw Error("unknown volume estimator '" + name + "' (expected auto, integrate or sample)");
}

const char* volume_estimator_name(VolumeEstimator e) {
    switch (e) {
    case VolumeEstimator::sample: return "sample";
    case VolumeEstimator::integrate: return "integrate";
    case VolumeEstimator::automatic: return "auto";
    }
    return "?";
}

void RenderStats::merge(const RenderStats& o) {
    eye_samples += o.eye_samples;
    receivers += o.receivers;
    connections += o.connections;
    connections_visible += o.connections_visible;
    path_leaks += o.path_leaks;
    shading_kills += o.shading_kills;
    piece_integral += o.piece_integral;
    piece_error += o.piece_error;
    solver.merge(o.solver);
}

const char* backend_name(Backend b) { return b == Backend::cpu ? "cpu" : "vulkan"; }

std::string settings_problem(const Scene& scene, const RenderSettings& rs, Backend backend) {
    if (backend == Backend::vulkan) {
        if (rs.solver.oracle == solver::Oracle::guaranteed)
            return "the guaranteed (Krawczyk) oracle runs on the CPU only: use --backend cpu or --oracle heuristic";
        if (rs.split_depth > gpu_layout::SNELL_MAX_SPLIT_DEPTH)
            return "--split-depth above " + std::to_string(gpu_layout::SNELL_MAX_SPLIT_DEPTH) +
                   " runs on the CPU only (the Vulkan eye chain keeps that many pending branches)";
        if (rs.volume_estimator == VolumeEstimator::automatic)
            return "the volume estimator 'auto' must be resolved before the Vulkan renderer is made "
                   "(cpu::resolve_volume_estimator)";
        if (rs.solver.heuristic_depth != SNELL_HEURISTIC_DEPTH || rs.solver.heuristic_kappa != SNELL_HEURISTIC_KAPPA)
            return "the Vulkan solver's heuristic oracle is compiled with D_H = " SNELL_STR(
                SNELL_HEURISTIC_DEPTH) " and kappa_H = " SNELL_STR(SNELL_HEURISTIC_KAPPA) ": other values run on the CPU only (--backend cpu)";
        if (rs.method == Method::walter && rs.volume_estimator == VolumeEstimator::integrate && rs.anchors > 64)
            return "--anchors above 64 is not supported (got " + std::to_string(rs.anchors) + ")";
    }
    if (rs.method == Method::pathtrace) {
        // A directional light first: a scene with a sun and no sphere light should hear about the sun.
        if (std::string why = pathtrace_directional_problem(scene); !why.empty()) return why;
        bool sphere = false;
        for (const Light& l : scene.lights) sphere |= l.radius > 0;
        if (!sphere) return scene.source + ": method pathtrace needs a sphere light (SNELL_light_sphere radius > 0)";
    }
    if (backend == Backend::vulkan && (!rs.solver.use_tree || !rs.solver.cull_sidedness || !rs.solver.cull_critical ||
                                       !rs.solver.cull_spindle || !rs.solver.cull_hcone))
        return "culling ablations (--no-tree, --no-cull-*) are CPU-only: use --backend cpu";
    return "";
}

}  // namespace snell
