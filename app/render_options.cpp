// Shared rendering options.
#include "app/render_options.h"

#include "scene/scene_edit.h"

#include <cmath>

namespace snell::app {

std::vector<OptionSpec> render_option_specs() {
    return {
        {"--method", "NAME",
         "walter (default: the refraction solver) | naive (shadow rays ignore refraction) | pathtrace (brute force; needs a sphere light)"},
        {"--spp", "N", "eye samples per pixel (default 16)"},
        {"--size", "WxH", "image size (default 512 wide, height from the camera's aspect ratio)"},
        {"--seed", "S", "random seed; the same seed gives the same image on any run and thread count (default 0)"},
        {"--sampler", "NAME",
         "sobol (default: padded Owen-scrambled Sobol pairs, progressive; CPU and Vulkan) | independent (round 1)"},
        {"--light", "X,Y,Z", "move the first light to this world position (it must stay outside every medium)"},
        {"--time-limit", "SEC", "stop after the pass that crosses SEC seconds; the image keeps its true spp"},
        {"--oracle", "NAME",
         "subdivision oracle for shading normals: heuristic (default) | guaranteed (Krawczyk, CPU only)"},
        {"--volume-estimator", "NAME",
         "walter inside media: auto (default: integrate where a small pilot render finds its pieces ending at folds, else sample; docs/volume_estimator.md) | integrate (follow each root found at the anchors along the eye ray and integrate its piece) | sample (round 1: the point value at each distance sample)"},
        {"--anchors", "K",
         "integrate: stratified anchors per medium segment whose roots' pieces are followed (default 4, at most 64)"},
        {"--fold-chains", "",
         "experiment (CPU integrate): follow a piece through a fold to the other root born there (less noise on the bumpy sphere, but biased by about +0.2% there: docs/volume_estimator.md)"},
        {"--no-fold-chains", "", "the default (kept so that scripts which name it still run)"},
        {"--no-curve-search", "",
         "CPU integrate: leave every piece to the anchors (by default the CPU first finds the pieces where the root curve crosses triangle edges, with their fold partners, and credits them fully: docs/volume_estimator.md)"},
        {"--volume-samples", "K", "distance samples per medium segment per eye sample (default 1)"},
        {"--split-depth", "N",
         "follow both the reflected and the transmitted branch (Fresnel weighted) at the first N boundary events instead of choosing one (default 1; Vulkan: at most 3)"},
        {"--max-depth", "N", "specular events on the eye chain (default 8)"},
        {"--d-eff-min", "D", "clamp effective distances below D (scene units; default 0 = off; clamps are reported)"},
        {"--no-tree", "", "ablation: test every boundary triangle instead of traversing the position-normal tree"},
        {"--no-cull-sidedness", "", "ablation: disable the sidedness culling test"},
        {"--no-cull-critical", "", "ablation: disable the critical-angle culling test"},
        {"--no-cull-spindle", "", "ablation: disable the spindle culling test"},
        {"--no-cull-hcone", "", "ablation: disable the half-vector cone (interval) culling test"},
        {"--no-cull-spot", "",
         "ablation: disable culling by a spot light's cone (CPU and Vulkan; the image is the same)"},
        {"--threads", "N", "CPU worker threads (default: all cores)"},
    };
}

OptionSpec default_light_option() {
    return {
        "--no-default-light", "",
        "a file with no light stays unlit (default: it gets a key light above and right of the camera, f3d's convention)"};
}

LoadOptions parse_load_options(const Command& cmd) {
    LoadOptions options;
    options.default_light = !cmd.has("--no-default-light");
    return options;
}

RenderSettings parse_render_settings(const Command& cmd, Scene& scene) {
    RenderSettings s;
    s.method = parse_method(cmd.get_choice("--method", "walter", {"walter", "naive", "pathtrace"}));
    s.spp = uint32_t(cmd.get_int("--spp", 16, 1, 1 << 24));
    if (cmd.has("--size")) {
        auto [w, h] = parse_size("--size", cmd.get("--size"), 16384);
        s.width = w, s.height = h;
    } else {
        s.width = 512;
        s.height = std::max(1, int(std::lround(512.0 / (scene.camera.aspect > 0 ? scene.camera.aspect : 1.0))));
    }
    s.seed = uint32_t(cmd.get_int("--seed", 0, 0, 0xffffffffLL));
    // The defaults are the converging ones of docs/volume_estimator.md: Sobol samples, the Fresnel split at the first
    // event and the `auto` volume estimator (resolved by the renderer, or by cpu::resolve_volume_estimator for Vulkan).
    s.sampler = cmd.get_choice("--sampler", "sobol", {"sobol", "independent"}) == "sobol" ? Sampler::sobol
                                                                                          : Sampler::independent;
    s.time_limit = cmd.get_double("--time-limit", 0.0, 0.0, 1e9);
    s.solver.oracle = cmd.get_choice("--oracle", "heuristic", {"heuristic", "guaranteed"}) == "guaranteed"
                          ? solver::Oracle::guaranteed
                          : solver::Oracle::heuristic;
    s.volume_samples = uint32_t(cmd.get_int("--volume-samples", 1, 1, 4096));
    s.anchors = uint32_t(cmd.get_int("--anchors", 4, 1, 64));
    if (cmd.has("--fold-chains") && cmd.has("--no-fold-chains"))
        throw UsageError("--fold-chains and --no-fold-chains contradict each other: give one");
    s.fold_chains = cmd.has("--fold-chains");
    s.curve_search = !cmd.has("--no-curve-search");  // the CPU's; the Vulkan renderer reports it off
    s.volume_estimator =
        parse_volume_estimator(cmd.get_choice("--volume-estimator", "auto", {"auto", "sample", "integrate"}));
    s.max_specular_depth = uint32_t(cmd.get_int("--max-depth", 8, 0, 64));
    s.split_depth = uint32_t(cmd.get_int("--split-depth", 1, 0, 8));
    s.solver.d_eff_min = cmd.get_double("--d-eff-min", 0.0, 0.0, 1e30);
    s.solver.use_tree = !cmd.has("--no-tree");
    s.solver.cull_sidedness = !cmd.has("--no-cull-sidedness");
    s.solver.cull_critical = !cmd.has("--no-cull-critical");
    s.solver.cull_spindle = !cmd.has("--no-cull-spindle");
    s.solver.cull_hcone = !cmd.has("--no-cull-hcone");
    s.solver.cull_spot = !cmd.has("--no-cull-spot");
    s.threads = uint32_t(cmd.get_int("--threads", 0, 0, 1024));
    if (cmd.has("--light")) {
        if (scene.lights.empty()) throw UsageError("--light: the scene has no light to move");
        std::vector<double> p = parse_vec3("--light", cmd.get("--light"));
        set_light_position(scene, 0, {p[0], p[1], p[2]});
    }
    return s;
}

}  // namespace snell::app
