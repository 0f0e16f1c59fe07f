// libFuzzer entry over the command-line parser (app/cli.cpp): the input is an argv, one argument per line;
// parsing and every typed getter must return a value in range or throw UsageError, never crash or hang.
#include "app/cli.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // --help prints the generated help to stdout; keep the fuzzer's log readable.
    if (!std::freopen("/dev/null", "w", stdout)) return 0;
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace snell::app;
    std::vector<std::string> args(1);
    for (size_t i = 0; i < size; ++i) {
        if (data[i] == '\n') args.emplace_back();
        else args.back() += char(data[i]);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // A command shaped like `snell render`: flags, numbers, choices, sizes, vectors and positionals.
    Command cmd("fuzz", "SCENE [options]", "the fuzz target's command",
                {{"--spp", "N", "samples"},
                 {"--size", "WxH", "size"},
                 {"--light", "X,Y,Z", "light"},
                 {"--exposure", "EV", "exposure"},
                 {"--method", "NAME", "method"},
                 {"--out", "FILE", "output"},
                 {"--quiet", "", "flag"}},
                {"SCENE", "OTHER"}, 0, 2);
    try {
        if (!cmd.parse(int(args.size()), argv.data(), 0)) return 0;
    } catch (const UsageError&) {
        return 0;
    }
    try {
        long long spp = cmd.get_int("--spp", 1, 1, 1 << 20);
        if (spp < 1 || spp > (1 << 20)) __builtin_trap();
    } catch (const UsageError&) {
    }
    try {
        double ev = cmd.get_double("--exposure", 0.0, -20.0, 20.0);
        if (!(ev >= -20.0 && ev <= 20.0)) __builtin_trap();
    } catch (const UsageError&) {
    }
    try {
        (void)cmd.get_choice("--method", "walter", {"walter", "naive", "pathtrace"});
    } catch (const UsageError&) {
    }
    try {
        if (cmd.has("--size")) {
            auto [w, h] = parse_size("--size", cmd.get("--size"), 16384);
            if (w < 1 || h < 1 || w > 16384 || h > 16384) __builtin_trap();
        }
    } catch (const UsageError&) {
    }
    try {
        if (cmd.has("--light")) {
            std::vector<double> v = parse_vec3("--light", cmd.get("--light"));
            if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) __builtin_trap();
        }
    } catch (const UsageError&) {
    }
    if (cmd.positionals().size() > 2) __builtin_trap();
    return 0;
}
