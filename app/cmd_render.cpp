// `snell render SCENE`: a headless render to .exr/.png/.pfm with progress, Ctrl-C and atomic outputs.
#include "app/cli.h"
#include "app/commands.h"
#include "app/progress.h"
#include "app/render_options.h"
#include "app/render_output.h"
#include "core/error.h"
#include "core/image.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"
#include "solver/connect.h"

#include <cstdio>
#include <filesystem>

namespace snell::app {

namespace {

Command render_command() {
    std::vector<OptionSpec> o = {
        {"--backend", "NAME", "vulkan (default: GPU or lavapipe) | cpu (the Embree reference renderer)"},
        {"--device", "NAME|INDEX", "Vulkan device to use (default: a real GPU when present, else lavapipe)"},
        {"--out", "FILE",
         "output image: .exr (float, with metadata), .png (tone-mapped) or .pfm (default: SCENE-NAME.png)"},
        {"--preview", "FILE.png", "also write a tone-mapped PNG of the result"},
        {"--variance", "FILE",
         "also write the variance of each pixel's estimate (sample variance / samples), .exr or .pfm"},
        {"--stats", "FILE.json",
         "write timings and solver counters (culling funnel, roots per receiver, Newton iterations ...)"},
        {"--exposure", "EV", "exposure in stops for .png output (default 0)"},
        {"--tonemap", "NAME", "tone mapper for .png output: pbr-neutral (default) | aces | linear"},
        {"--quiet", "", "no progress output"},
    };
    for (const OptionSpec& s : render_option_specs()) o.push_back(s);
    o.push_back(default_light_option());
    return Command(
        "render", "SCENE [options]",
        "Renders SCENE headless and writes the image. Single scattering inside refractive media is connected to\n"
        "the lights by the chosen --method; Ctrl-C stops after the current pass and writes the image with its\n"
        "true sample count (exit 130); a second Ctrl-C kills. Outputs are written atomically: a failed or\n"
        "interrupted run never damages an existing file.",
        o, {"SCENE"}, 1, 1);
}

void check_output_path(const std::string& option, const std::string& path, bool allow_png) {
    ImageFormat f = image_format_from_path(path);  // throws on an unknown extension
    if (!allow_png && f == ImageFormat::png)
        throw UsageError(option + " must be .exr or .pfm (float data), got '" + path + "'");
    std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw UsageError(option + ": the folder '" + dir.string() + "' does not exist");
}

}  // namespace

int run_render(int argc, char** argv, int first) {
    Command cmd = render_command();
    if (!cmd.parse(argc, argv, first)) return k_exit_ok;
    const std::string scene_path = cmd.positionals()[0];
    const std::string backend = cmd.get_choice("--backend", "vulkan", {"vulkan", "cpu"});
    std::string out = cmd.get("--out", std::filesystem::path(scene_path).stem().string() + ".png");
    check_output_path("--out", out, true);
    if (cmd.has("--variance")) check_output_path("--variance", cmd.get("--variance"), false);
    if (cmd.has("--preview")) {
        check_output_path("--preview", cmd.get("--preview"), true);
        if (image_format_from_path(cmd.get("--preview")) != ImageFormat::png)
            throw UsageError("--preview must be a .png file");
    }
    if (cmd.has("--stats") && std::filesystem::path(cmd.get("--stats")).extension() != ".json")
        throw UsageError("--stats must name a .json file");
    ToneMapper mapper =
        parse_tone_mapper(cmd.get_choice("--tonemap", "pbr-neutral", {"pbr-neutral", "aces", "linear"}));
    float exposure = float(cmd.get_double("--exposure", 0.0, -40.0, 40.0));
    const bool quiet = cmd.has("--quiet");

    Scene scene = load_scene(scene_path, LoadLimits{}, parse_load_options(cmd));
    RenderSettings settings = parse_render_settings(cmd, scene);
    if (!quiet)
        for (const std::string& w : scene.warnings) std::fprintf(stderr, "snell render: warning: %s\n", w.c_str());
    if (cmd.has("--device") && backend != "vulkan") throw UsageError("--device applies to --backend vulkan only");

    const std::atomic<bool>* interrupted = install_interrupt_handler();
    Progress progress("render " + std::filesystem::path(scene_path).filename().string(), quiet);
    auto report = [&](double f, uint32_t spp) {
        progress.update(f, std::to_string(spp) + "/" + std::to_string(settings.spp) + " spp");
    };
    gpu::ContextOptions options;
    options.device = cmd.get("--device");
    std::unique_ptr<Renderer> renderer =
        make_renderer(backend == "vulkan" ? Backend::vulkan : Backend::cpu, scene, settings, options);
    settings = renderer->settings();
    if (!quiet && backend == "vulkan") std::fprintf(stderr, "snell render: %s\n", renderer->device_name().c_str());
    RenderResult result = renderer->render(report, interrupted);
    if (result.gpu_budget_hits)
        std::fprintf(stderr,
                     "snell render: warning: %u GPU invocations stopped at lavapipe's loop budget (shared by "
                     "8 invocations) and lost part of their work; the image may be slightly dark where they "
                     "fell (--backend cpu has no budget)\n",
                     result.gpu_budget_hits);
    if (result.gpu_truncated)
        std::fprintf(stderr,
                     "snell render: warning: the Vulkan driver cut %u invocations short (lavapipe's loop limit);"
                     " the image is biased: use --backend cpu\n",
                     result.gpu_truncated);
    // Both backends keep SNELL_MAX_CONNECTIONS (16) roots per receiver query; a root past them is lost (never seen on
    // the committed scenes: the bumpy sphere reaches 12).
    if (result.stats.solver.root_overflows)
        std::fprintf(stderr,
                     "snell render: warning: %llu roots were lost to a receiver's full list of %u (root_overflows)\n",
                     (unsigned long long)result.stats.solver.root_overflows, unsigned(solver::k_max_connections));

    if (result.spp == 0) {
        std::fprintf(stderr, "snell render: interrupted before the first pass completed; nothing written\n");
        return k_exit_interrupted;
    }
    char summary[256];
    std::snprintf(summary, sizeof summary, "%u spp in %.2f s (%.3g samples/s)%s", result.spp, result.seconds,
                  result.seconds > 0 ? double(result.spp) * settings.width * settings.height / result.seconds : 0.0,
                  result.interrupted    ? ", interrupted"
                  : result.time_limited ? ", time limit reached"
                                        : "");
    progress.finish(summary);

    auto meta = render_metadata(settings, result, scene_path, backend);
    result.mean.metadata = meta;
    write_image(out, result.mean, mapper, exposure);
    if (cmd.has("--preview")) write_image(cmd.get("--preview"), result.mean, mapper, exposure);
    if (cmd.has("--variance")) {
        result.variance.metadata = meta;
        result.variance.metadata["snell.content"] = "variance of the per-pixel mean";
        write_image(cmd.get("--variance"), result.variance);
    }
    if (cmd.has("--stats")) write_file_atomic(cmd.get("--stats"), stats_json(settings, result, scene_path, backend));
    if (result.stats.solver.clamped && !quiet)
        std::fprintf(stderr, "snell render: %llu connections had their effective distance clamped at %g\n",
                     (unsigned long long)result.stats.solver.clamped, settings.solver.d_eff_min);
    return result.interrupted ? k_exit_interrupted : k_exit_ok;
}

}  // namespace snell::app
