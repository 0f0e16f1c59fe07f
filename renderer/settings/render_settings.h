// What to render and how, shared by both backends (CPU reference and Vulkan), and what a render returns.
// Its own folder (renderer/settings/), above the solver whose options it carries and below both backends, so that
// neither the solver holds renderer settings nor a backend owns what the other needs.
#pragma once

#include "core/image.h"
#include "core/rng.h"
#include "scene/scene.h"
#include "solver/solver_types.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace snell {

/// The light-transport estimator for receivers inside media (transport.md).
enum class Method : uint32_t {
    walter = 0,     ///< deterministic refraction connections (the solver), the default
    naive = 1,      ///< shadow rays that ignore refraction: straight to the light, boundary transparent
    pathtrace = 2,  ///< brute force of the same path space; needs sphere lights
};

Method parse_method(const std::string& name);  ///< throws snell::Error
const char* method_name(Method m);

/// How `walter` estimates ∫ Tr·σ_s·L_ss(V(t)) dt over an eye segment in a medium (docs/volume_estimator.md).
enum class VolumeEstimator : uint32_t {
    sample = 0,     ///< round 1: L_ss at the anchor divided by the anchor's pdf (the paper's estimator)
    integrate = 1,  ///< each root found at the anchors is followed along t and its piece integrated
    automatic = 2,  ///< the command line's default: `integrate` where the scene's pieces end at folds, else `sample`
                    ///< (a pilot render decides: cpu/volume_choice.h); renderers receive it resolved
};

/// How an `automatic` volume estimator was resolved (docs/volume_estimator.md, "Choosing the estimator").
struct VolumeEstimatorChoice {
    bool automatic = false;   ///< the estimator was chosen by the pilot, not given
    uint64_t piece_ends = 0;  ///< the pilot's traced piece ends (each piece followed to both ends)
    uint64_t fold_ends = 0;   ///< of which ended where the root vanished at a fold
    double seconds = 0.0;     ///< the pilot's time
};

VolumeEstimator parse_volume_estimator(const std::string& name);  ///< throws snell::Error
const char* volume_estimator_name(VolumeEstimator e);

struct RenderSettings {
    int width = 512;
    int height = 512;
    uint32_t spp = 16;  ///< eye samples per pixel
    uint32_t seed = 0;  ///< the RNG key: same seed, same image on any run and thread count
    Sampler sampler =
        Sampler::independent;  ///< sobol draws the eye sample's dimensions from Sobol pairs (the CLI's default)
    Method method = Method::walter;
    uint32_t volume_samples = 1;  ///< distance samples per medium segment per eye sample (stratified)
    uint32_t anchors = 4;         ///< integrate: stratified anchors per medium segment (pieces shared among them)
    bool curve_search = false;    ///< CPU integrate: pieces crossing triangle edges found first, credited with P = 1
    bool fold_chains = false;     ///< CPU integrate: a piece ending at a fold chains to the other root born there
                                  ///< (off by default: slightly biased, docs/volume_estimator.md "Fold chains")
    VolumeEstimator volume_estimator = VolumeEstimator::sample;  ///< walter only; naive/pathtrace always sample
    VolumeEstimatorChoice volume_choice;  ///< set when volume_estimator was resolved from `automatic`
    uint32_t max_specular_depth = 8;      ///< reflect/refract events on the eye chain before the path ends
    uint32_t split_depth = 0;             ///< CPU: the first this many boundary events follow both branches (Fresnel
                                          ///< weighted) instead of choosing one; 0 = round 1's choice everywhere
    double time_limit = 0.0;              ///< seconds; 0 = none. Stops after the pass that crosses it.
    uint32_t threads = 0;                 ///< CPU worker threads; 0 = all hardware threads
    solver::SolverOptions solver;         ///< oracle, culling ablations, effective-distance clamp
    std::vector<uint32_t> snapshots;      ///< also keep the mean after these sample counts (the benchmark's sweep)
};

/// Renderer counters beyond the solver's (summed over the render).
struct RenderStats {
    uint64_t eye_samples = 0;
    uint64_t receivers = 0;            ///< receiver × light-sample queries
    uint64_t connections = 0;          ///< connections found (before visibility)
    uint64_t connections_visible = 0;  ///< connections that passed both visibility tests
    uint64_t path_leaks = 0;           ///< eye paths ended by an inconsistent medium transition (rounding)
    uint64_t shading_kills = 0;        ///< eye paths ended because a shading normal sent them the wrong way
    double piece_integral = 0;  ///< integrate: Σ over pieces of their integral's luminance (the scale of the next)
    double piece_error = 0;     ///< integrate: Σ |integral − integral from every other node| (error estimate)
    solver::SolverStats solver;
    void merge(const RenderStats& o);
};

struct RenderResult {
    Image mean;                ///< per-pixel mean radiance
    Image variance;            ///< per-pixel variance of the mean (sample variance / samples)
    uint32_t spp = 0;          ///< samples per pixel actually completed
    double seconds = 0.0;      ///< wall time of the sampling
    bool interrupted = false;  ///< stopped by the cancel flag (Ctrl-C)
    bool time_limited = false;
    std::string device;  ///< e.g. "cpu (2 threads)" or the Vulkan device name
    RenderStats stats;
    std::vector<uint32_t> snapshot_spp;    ///< for each kept snapshot: its sample count,
    std::vector<double> snapshot_seconds;  ///< the sampling time until then,
    std::vector<Image> snapshot_means;     ///< and the mean image
    uint32_t gpu_max_loop = 0;             ///< Vulkan: largest per-invocation loop count (lavapipe budget 65 535)
    uint32_t gpu_max_group_loop = 0;       ///< Vulkan on lavapipe: largest SIMD group's loop count (its budget)
    uint32_t gpu_loop_undercount = 0;      ///< SNELL_LOOP_AUDIT=1: most the driver counted beyond a group's count
    uint32_t gpu_budget_hits = 0;  ///< Vulkan: invocations that stopped at their loop budget (roots lost; reported)
    uint32_t gpu_truncated = 0;    ///< Vulkan: invocations lavapipe cut short (must be 0)
    uint64_t gpu_ghost_roots = 0;  ///< Vulkan: f32 roots the f64 confirmation rejected (0 without shaderFloat64)
    bool gpu_f64_confirmation = false;  ///< Vulkan: roots confirmed in f64 (the device has shaderFloat64)
};

/// Called after each completed pass: (fraction of the requested work done, samples per pixel done).
using ProgressFn = std::function<void(double, uint32_t)>;

/// Which renderer runs: the Embree CPU reference or the Vulkan compute renderer.
enum class Backend : uint32_t { cpu = 0, vulkan = 1 };
const char* backend_name(Backend b);

/// Why `settings` cannot be rendered on `scene` by `backend`, as the one-line error the user sees ("" when they can):
/// the one check of settings, which both renderers' constructors apply (so a renderer made directly refuses what the
/// command line would) and the factory (render/renderer.h) relies on. The Vulkan backend also needs the `auto`
/// volume estimator resolved first (render/renderer.h does so).
std::string settings_problem(const Scene& scene, const RenderSettings& settings, Backend backend);

}  // namespace snell
