// Render metadata and the statistics JSON document.
#include "app/render_output.h"

#include <cstdio>
#include <sstream>

namespace snell::app {

namespace {

std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\', out += c;
        else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else out += c;
    }
    return out + "\"";
}

}  // namespace

std::map<std::string, std::string> render_metadata(const RenderSettings& s, const RenderResult& r,
                                                   const std::string& scene, const std::string& backend) {
    std::map<std::string, std::string> m;
    m["snell.scene"] = scene;
    m["snell.spp"] = std::to_string(r.spp);
    m["snell.spp_requested"] = std::to_string(s.spp);
    m["snell.seed"] = std::to_string(s.seed);
    m["snell.method"] = method_name(s.method);
    m["snell.backend"] = backend;
    m["snell.device"] = r.device;
    m["snell.time_seconds"] = num(r.seconds);
    m["snell.size"] = std::to_string(s.width) + "x" + std::to_string(s.height);
    m["snell.volume_samples"] = std::to_string(s.volume_samples);
    m["snell.volume_estimator"] = volume_estimator_name(s.volume_estimator);
    if (s.volume_choice.automatic)
        m["snell.volume_estimator_choice"] = "auto: " + std::to_string(s.volume_choice.fold_ends) + " of " +
                                             std::to_string(s.volume_choice.piece_ends) + " pilot piece ends at folds";
    m["snell.sampler"] = s.sampler == Sampler::sobol ? "sobol" : "independent";
    m["snell.split_depth"] = std::to_string(s.split_depth);
    if (s.volume_estimator == VolumeEstimator::integrate) m["snell.anchors"] = std::to_string(s.anchors);
    if (s.volume_estimator == VolumeEstimator::integrate) m["snell.curve_search"] = s.curve_search ? "on" : "off";
    m["snell.oracle"] = s.solver.oracle == solver::Oracle::guaranteed ? "guaranteed" : "heuristic";
    m["snell.interrupted"] = r.interrupted ? "true" : "false";
    // A clamp is always reported (method.md §8.6): its value and how many contributions it changed.
    m["snell.d_eff_min"] = num(s.solver.d_eff_min);
    m["snell.clamped_connections"] = std::to_string(r.stats.solver.clamped);
    return m;
}

std::string stats_json(const RenderSettings& s, const RenderResult& r, const std::string& scene,
                       const std::string& backend) {
    const solver::SolverStats& v = r.stats.solver;
    double samples = double(r.spp) * s.width * s.height;
    std::ostringstream o;
    o << "{\n";
    auto kv = [&](const char* k, const std::string& val, bool last = false) {
        o << "  " << json_string(k) << ": " << val << (last ? "\n" : ",\n");
    };
    kv("scene", json_string(scene));
    kv("backend", json_string(backend));
    kv("device", json_string(r.device));
    kv("method", json_string(method_name(s.method)));
    kv("volume_estimator", json_string(volume_estimator_name(s.volume_estimator)));
    if (s.volume_choice.automatic)
        kv("volume_estimator_choice",
           "{\"requested\": \"auto\", \"pilot_piece_ends\": " + std::to_string(s.volume_choice.piece_ends) +
               ", \"pilot_fold_ends\": " + std::to_string(s.volume_choice.fold_ends) +
               ", \"pilot_seconds\": " + num(s.volume_choice.seconds) + "}");
    kv("curve_search", s.volume_estimator == VolumeEstimator::integrate && s.curve_search ? "true" : "false");
    kv("oracle", json_string(s.solver.oracle == solver::Oracle::guaranteed ? "guaranteed" : "heuristic"));
    kv("width", std::to_string(s.width));
    kv("height", std::to_string(s.height));
    kv("spp", std::to_string(r.spp));
    kv("spp_requested", std::to_string(s.spp));
    kv("seed", std::to_string(s.seed));
    kv("interrupted", r.interrupted ? "true" : "false");
    kv("time_limited", r.time_limited ? "true" : "false");
    kv("time_seconds", num(r.seconds));
    kv("samples_per_second", num(r.seconds > 0 ? samples / r.seconds : 0));
    kv("eye_samples", std::to_string(r.stats.eye_samples));
    kv("receivers_queried", std::to_string(r.stats.receivers));
    kv("connections", std::to_string(r.stats.connections));
    kv("connections_visible", std::to_string(r.stats.connections_visible));
    kv("roots_per_receiver", num(r.stats.receivers ? double(r.stats.connections) / double(r.stats.receivers) : 0));
    kv("tree_nodes_visited", std::to_string(v.nodes_visited));
    kv("nodes_culled", "{\"sidedness\": " + std::to_string(v.nodes_culled[0]) + ", \"critical\": " +
                           std::to_string(v.nodes_culled[1]) + ", \"spindle\": " + std::to_string(v.nodes_culled[2]) +
                           ", \"hcone\": " + std::to_string(v.nodes_culled[3]) + "}");
    kv("triangles_tested", std::to_string(v.triangles_tested));
    kv("triangles_culled", "{\"plane_sidedness\": " + std::to_string(v.triangles_culled[0]) +
                               ", \"hcone\": " + std::to_string(v.triangles_culled[1]) +
                               ", \"spindle\": " + std::to_string(v.triangles_culled[2]) +
                               ", \"critical\": " + std::to_string(v.triangles_culled[3]) + "}");
    kv("spot_culled", std::to_string(v.spot_culled));
    kv("triangles_solved", std::to_string(v.triangles_solved));
    kv("triangles_excluded", std::to_string(v.triangles_excluded));
    kv("newton_1d_iterations", std::to_string(v.newton_1d_iterations));
    kv("gauss_newton_runs", std::to_string(v.gauss_newton_runs));
    kv("gauss_newton_iterations", std::to_string(v.gauss_newton_iterations));
    kv("gauss_newton_failures", std::to_string(v.gauss_newton_failures));
    kv("subdivisions", std::to_string(v.subdivisions));
    kv("subtriangles_excluded", std::to_string(v.subtriangles_excluded));
    kv("krawczyk_tests", std::to_string(v.krawczyk_tests));
    kv("uncertified_roots", std::to_string(v.uncertified_roots));
    kv("duplicates_merged", std::to_string(v.duplicates_merged));
    kv("rejected_sidedness", std::to_string(v.rejected_sidedness));
    kv("stack_overflows", std::to_string(v.stack_overflows));
    kv("root_overflows", std::to_string(v.root_overflows));
    kv("d_eff_min", num(s.solver.d_eff_min));
    kv("clamped_contributions", std::to_string(v.clamped));
    // integrate: the pieces followed along eye segments, how they ended, and the quadrature's error estimate (the
    // difference to the same rule on every other node, relative to the pieces' total; docs/volume_estimator.md).
    kv("pieces_traced", std::to_string(v.pieces_traced));
    kv("piece_nodes", std::to_string(v.piece_nodes));
    kv("piece_crossings", std::to_string(v.piece_crossings));
    kv("pieces_shared", std::to_string(v.pieces_shared));
    kv("fold_partners", std::to_string(v.fold_partners));
    kv("fold_chains_cut", std::to_string(v.chains_cut));
    kv("curve_nodes", std::to_string(v.curve_nodes));
    kv("curve_triangles", std::to_string(v.curve_triangles));
    kv("curve_seeds", std::to_string(v.curve_seeds));
    kv("curve_pieces", std::to_string(v.curve_pieces));
    kv("curve_retraced", std::to_string(v.curve_retraced));
    kv("piece_ends", "{\"segment\": " + std::to_string(v.piece_ends[0]) + ", \"edge\": " +
                         std::to_string(v.piece_ends[1]) + ", \"vanished\": " + std::to_string(v.piece_ends[2]) +
                         ", \"budget\": " + std::to_string(v.piece_ends[3]) + "}");
    kv("quadrature_relative_error", num(r.stats.piece_integral > 0 ? r.stats.piece_error / r.stats.piece_integral : 0));
    kv("path_leaks", std::to_string(r.stats.path_leaks));
    kv("gpu_max_loop_iterations", std::to_string(r.gpu_max_loop));
    kv("gpu_max_group_loop_iterations", std::to_string(r.gpu_max_group_loop));
    kv("gpu_loop_undercount", std::to_string(r.gpu_loop_undercount));
    kv("gpu_loop_budget_hits", std::to_string(r.gpu_budget_hits));
    kv("gpu_truncated_invocations", std::to_string(r.gpu_truncated));
    kv("gpu_f64_root_confirmation", r.gpu_f64_confirmation ? "true" : "false");
    kv("gpu_ghost_roots_rejected", std::to_string(r.gpu_ghost_roots));
    kv("shading_kills", std::to_string(r.stats.shading_kills), true);
    o << "}\n";
    return o.str();
}

}  // namespace snell::app
