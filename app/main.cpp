// The `snell` executable: dispatches to its commands and turns errors into one line and an exit code.
#include "app/cli.h"
#include "app/commands.h"
#include "core/error.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

const char* k_overview =
    "snell - single scattering in refractive media with triangle-mesh boundaries\n"
    "(Walter, Zhao, Holzschuch, Bala, SIGGRAPH 2009): every refraction path from a point in the medium\n"
    "to a light is found deterministically, on the GPU (Vulkan compute) and on the CPU (Embree).\n"
    "\n"
    "usage: snell <command> [options]\n"
    "\n"
    "commands:\n"
    "  view SCENE      interactive viewer: progressive refinement, movable light, walter/naive comparison\n"
    "  render SCENE    headless render to .exr/.png/.pfm (Vulkan by default, --backend cpu for the reference)\n"
    "  info SCENE      scene summary and the machinery the renderers will run for it\n"
    "  diff A B        compare two images (z-test with variance images, or per-pixel tolerance)\n"
    "  bench           speed against error: sweeps, plots and tables against a converged reference\n"
    "\n"
    "Run 'snell <command> --help' for a command's options. Scenes are glTF 2.0 (.gltf/.glb); see\n"
    "docs/scene-format.md. Exit codes: 0 success, 1 failure (diff: images differ), 2 bad arguments or\n"
    "bad input, 130 interrupted.\n";

}  // namespace

int main(int argc, char** argv) {
    using namespace snell::app;
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
        std::fputs(k_overview, argc < 2 ? stderr : stdout);
        return argc < 2 ? k_exit_usage : k_exit_ok;
    }
    if (!std::strcmp(argv[1], "--version")) {
        std::puts("snell 0.1.0");
        return k_exit_ok;
    }
    std::string command = argv[1];
    try {
        if (command == "info") return run_info(argc, argv, 2);
        if (command == "render") return run_render(argc, argv, 2);
        if (command == "diff") return run_diff(argc, argv, 2);
        if (command == "view") return run_view(argc, argv, 2);
        if (command == "bench") return run_bench(argc, argv, 2);
        std::fprintf(stderr, "snell: error: unknown command '%s' (see snell --help)\n", command.c_str());
        return k_exit_usage;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "snell %s: error: %s\n", command.c_str(), e.what());
        return k_exit_usage;
    } catch (const snell::Error& e) {
        std::fprintf(stderr, "snell %s: error: %s\n", command.c_str(), e.what());
        return k_exit_usage;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "snell %s: error: out of memory\n", command.c_str());
        return k_exit_failure;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "snell %s: error: %s\n", command.c_str(), e.what());
        return k_exit_failure;
    }
}
