// `snell bench`: the speed-against-error benchmark (app/bench/bench.h).
#include "app/bench/bench.h"
#include "app/cli.h"
#include "app/commands.h"

#include <filesystem>
#include <sstream>

namespace snell::app {

namespace {

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

int run_bench(int argc, char** argv, int first) {
    Command cmd(
        "bench", "[options]",
        "Speed against error. For each scene: a converged CPU walter reference (cached under OUT/cache with its\n"
        "settings and the scene's hash), then for each backend and method a sweep of sample counts recording wall\n"
        "time, samples/s, relative RMSE and 1 - SSIM against it, and the component ablations of the paper (no\n"
        "hierarchy, each culling test off, the guaranteed oracle). Writes OUT/bench.csv, OUT/SCENE.svg (+ .png when\n"
        "ImageMagick is installed) and OUT/summary.md with time-to-1% and time-to-5% and each method's ratio to\n"
        "walter. The seven paper analogues by default; --quick finishes in under two minutes.",
        {
            {"--scenes", "LIST",
             "comma-separated asset names or paths (default: the seven W09 analogues and their sphere-light variants)"},
            {"--out", "DIR", "output folder (default ./snell-bench)"},
            {"--quick", "", "a smoke run: two small scenes at 32x32, few samples (CI)"},
            {"--backends", "LIST", "vulkan,cpu (default both; vulkan is skipped with a note when no device exists)"},
            {"--methods", "LIST",
             "walter,naive,pathtrace (default all; pathtrace only where the scene has a sphere light)"},
            {"--size", "WxH", "image size (default 128x128)"},
            {"--reference-spp", "N", "samples per pixel of the reference (default 1024)"},
            {"--max-spp", "N", "largest sample count of a sweep (powers of two; default 256)"},
            {"--curve-seconds", "S", "time budget of each curve (default 120)"},
            {"--ablation-spp", "N", "samples per pixel of each ablation render (default 8)"},
            {"--no-ablations", "", "skip the component ablations"},
            {"--volume-samples", "K", "distance samples per medium segment (default 1)"},
            {"--configs", "LIST",
             "walter's settings side by side: round1 (sample, independent; the baseline build's) and converging (the defaults now: Sobol, split depth 1 and the auto volume estimator); default both"},
            {"--device", "NAME|INDEX", "Vulkan device"},
        },
        {}, 0, 0);
    if (!cmd.parse(argc, argv, first)) return k_exit_ok;
    BenchOptions o;
    o.assets_dir = std::string(SNELL_ASSETS_DIR);
    o.quick = cmd.has("--quick");
    if (o.quick) {
        o.scenes = {"cuboctahedron_sphere_light", "glass_tile_sphere_light"};
        o.width = o.height = 32;
        o.reference_spp = 64;
        o.max_spp = 8;
        o.curve_seconds = 10;
        o.ablation_spp = 2;
    } else {
        o.scenes = {"teapot",
                    "cuboctahedron",
                    "amber",
                    "glass_tile",
                    "glass_mosaic",
                    "pool",
                    "bumpy_sphere",
                    "cuboctahedron_sphere_light",
                    "glass_tile_sphere_light",
                    "pool_sphere_light",
                    "bumpy_sphere_sphere_light",
                    "pool_sun"};
    }
    if (cmd.has("--scenes")) o.scenes = split_list(cmd.get("--scenes"));
    if (o.scenes.empty()) throw UsageError("--scenes lists no scene");
    o.out = cmd.get("--out", o.out);
    if (cmd.has("--backends")) {
        o.backends = split_list(cmd.get("--backends"));
        for (const auto& b : o.backends)
            if (b != "vulkan" && b != "cpu") throw UsageError("--backends: unknown backend '" + b + "'");
    }
    if (cmd.has("--methods")) {
        o.methods.clear();
        for (const auto& m : split_list(cmd.get("--methods"))) {
            if (m != "walter" && m != "naive" && m != "pathtrace")
                throw UsageError("--methods: unknown method '" + m + "'");
            o.methods.push_back(parse_method(m));
        }
    }
    if (cmd.has("--configs")) {
        o.configs = split_list(cmd.get("--configs"));
        for (const auto& c : o.configs)
            if (c != "round1" && c != "converging") throw UsageError("--configs: unknown configuration '" + c + "'");
        if (o.configs.empty()) throw UsageError("--configs lists no configuration");
    }
    if (cmd.has("--size")) {
        auto [w, h] = parse_size("--size", cmd.get("--size"), 4096);
        o.width = w, o.height = h;
    }
    o.reference_spp = uint32_t(cmd.get_int("--reference-spp", o.reference_spp, 1, 1 << 20));
    o.max_spp = uint32_t(cmd.get_int("--max-spp", o.max_spp, 1, 1 << 20));
    o.curve_seconds = cmd.get_double("--curve-seconds", o.curve_seconds, 0.1, 1e7);
    o.ablation_spp = uint32_t(cmd.get_int("--ablation-spp", o.ablation_spp, 1, 1 << 20));
    o.ablations = !cmd.has("--no-ablations");
    o.volume_samples = uint32_t(cmd.get_int("--volume-samples", 1, 1, 4096));
    o.device = cmd.get("--device");
    return run_benchmark(o);
}

}  // namespace snell::app
