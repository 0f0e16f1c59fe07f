// The `snell` commands: each takes the whole argv and the index of its first own argument, returns the exit code.
#pragma once

namespace snell::app {

int run_info(int argc, char** argv, int first);
int run_render(int argc, char** argv, int first);
int run_diff(int argc, char** argv, int first);
int run_view(int argc, char** argv, int first);
int run_bench(int argc, char** argv, int first);

/// Exit codes shared by every command.
inline constexpr int k_exit_ok = 0;
inline constexpr int k_exit_failure = 1;  ///< runtime failure, or `diff`: images differ
inline constexpr int k_exit_usage = 2;    ///< bad arguments or bad input file
inline constexpr int k_exit_interrupted = 130;

}  // namespace snell::app
