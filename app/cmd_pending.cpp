// Commands whose implementation arrives in later issues: they document themselves and refuse clearly.
#include "app/cli.h"
#include "app/commands.h"

#include <cstdio>

namespace snell::app {

namespace {

int pending(const char* name, const char* synopsis, const char* description, int argc, char** argv, int first) {
    Command cmd(name, synopsis, description, {}, {}, 0, 64);
    for (int i = first; i < argc; ++i)
        if (std::string(argv[i]) == "--help") {
            std::fputs(cmd.help().c_str(), stdout);
            return k_exit_ok;
        }
    std::fprintf(stderr, "snell %s: error: not implemented yet in this build\n", name);
    return k_exit_failure;
}

} // namespace

int run_view(int argc, char** argv, int first) {
    return pending("view", "SCENE [options]", "Interactive viewer (not implemented yet).", argc, argv, first);
}
int run_bench(int argc, char** argv, int first) {
    return pending("bench", "[options]", "Speed-against-error benchmark (not implemented yet).", argc, argv, first);
}

} // namespace snell::app
