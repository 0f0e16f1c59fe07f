// The CPU reference's estimator of transport.md for one eye sample: the Fresnel-chosen specular eye chain (medium
// boundaries and thin panes), medium segments with stratified distance samples, volume and surface receivers
// connected to the lights by the chosen method (walter, naive, pathtrace), and ordinary direct light on opaque
// surfaces outside media.
#pragma once

#include "core/rng.h"
#include "cpu/embree_scene.h"
#include "scene/scene.h"
#include "solver/scene_analysis.h"
#include "solver/boundary_mesh.h"
#include "solver/connect.h"
#include "settings/render_settings.h"
#include "solver/curve_search.h"
#include "solver/root_curve.h"

#include <vector>

namespace snell::cpu {

/// Everything an eye sample reads; built once per render, shared read-only by the worker threads.
struct TransportContext {
    const Scene* scene = nullptr;
    RenderSettings settings;
    SceneAnalysis analysis;
    std::unique_ptr<EmbreeScene> embree;
    std::vector<solver::BoundaryMesh> meshes;  ///< one per boundary (index = medium index)
    std::vector<bool> inner_visibility;        ///< per boundary: V→P visibility needed (§9.6)
    std::vector<glm::dvec3> geometric_normal;  ///< per scene triangle, unit, from the winding
    double ray_eps = 1e-5;                     ///< offset for spawned rays and shortened segments (scene units)
    bool panes = false;                        ///< the scene has thin panes: visibility rays walk through them
};

/// Per-thread scratch (reused connection lists, the half piece being followed and its values).
struct Scratch {
    std::vector<solver::Connection> connections;
    solver::HalfPiece half;
    solver::TraceOptions trace;
    std::vector<double> t;
    std::vector<glm::dvec3> value;
    std::vector<solver::TracedPiece> found;
    std::vector<solver::CurveSeed> curve_seeds;
    uint32_t segment = 0;  ///< medium segments of the current eye sample so far: keys their random streams
};

/// Radiance arriving at the camera through film point (fx, fy) of an image of aspect `aspect`.
glm::dvec3 trace_eye_sample(const TransportContext& c, Rng& rng, double fx, double fy, double aspect, Scratch& scratch,
                            RenderStats& stats);

}  // namespace snell::cpu
