// Names of the render methods, and merging of render counters.
#include "solver/render_settings.h"

#include "core/error.h"

namespace snell {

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

}  // namespace snell
