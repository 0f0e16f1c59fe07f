// `snell bench`: speed against error. For each scene a converged CPU `walter` reference (cached on disk with its
// settings and the scene's hash), then per backend and method a sweep of sample counts recording wall time,
// samples per second, relative RMSE and 1 − SSIM against the reference; the paper's component ablations; a CSV,
// one log–log plot per scene and a markdown summary with time-to-1% and time-to-5%.
#pragma once

#include "settings/render_settings.h"

#include <string>
#include <vector>

namespace snell::app {

struct BenchOptions {
    std::vector<std::string> scenes;  ///< asset names (assets/NAME.glb) or paths
    std::string out = "snell-bench";
    bool quick = false;
    std::vector<std::string> backends = {"vulkan", "cpu"};
    std::vector<Method> methods = {Method::walter, Method::naive, Method::pathtrace};
    std::vector<std::string> configs = {"round1", "converging"};  ///< walter's settings, side by side (bench.cpp)
    int width = 128, height = 128;
    uint32_t reference_spp = 1024;
    uint32_t max_spp = 256;
    double curve_seconds = 120;  ///< time budget of each backend/method curve
    uint32_t volume_samples = 1;
    bool ablations = true;
    uint32_t ablation_spp = 8;
    std::string device;
    std::string assets_dir;  ///< where scene names resolve
};

/// Runs the benchmark; returns the exit code.
int run_benchmark(const BenchOptions& options);

}  // namespace snell::app
