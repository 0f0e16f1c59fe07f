// `snell diff A B`: the regression diff, on the same comparison code the render tests use (core/image_compare.h).
#include "app/cli.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/image_compare.h"

#include <cstdio>

namespace snell::app {

int run_diff(int argc, char** argv, int first) {
    Command cmd("diff", "A B [options]",
                "Compares image A against reference B (.exr, .pfm or .png).\n"
                "With variance images (--var-a, --var-b: the variance of each pixel's estimate, as `snell\n"
                "render --variance` writes) three z-tests run, z = (a - b)/sqrt(var_a + var_b), each at a\n"
                "Sidak-corrected family-wise level --alpha:\n"
                "  per pixel-channel: at least --min-pass of the pixel-channels must pass;\n"
                "  image mean: each channel's mean difference against its variance sum(var_a + var_b)/n^2\n"
                "    (a bias spread over the whole image, far below any one pixel's limit);\n"
                "  block means: of --block x --block pixels, at least --min-pass of the block-channels\n"
                "    must pass (a bias on one region).\n"
                "Without variances a pixel-channel passes when |a - b| <= --abs-tol + --rel-tol*|b| and\n"
                "the images match when at most --max-fail of them fail.\n"
                "Prints the means, mean and max error (with the worst pixel), relative RMSE (RMSE / mean\n"
                "|B|), each test's outcome and the verdict: DIFFERENT when any test fails. Exit 0: match,\n"
                "1: different, 2: bad input.",
                {
                    {"--var-a", "FILE", "variance image of A"},
                    {"--var-b", "FILE", "variance image of B"},
                    {"--alpha", "P", "z-tests: family-wise false-failure rate of each (default 0.01)"},
                    {"--min-pass", "F", "z-tests: pixel/block-channels that must pass (default 0.9975)"},
                    {"--block", "N", "block z-test: block side in pixels (default 8; 0: off)"},
                    {"--abs-tol", "X", "tolerance test: absolute part (default 0.001)"},
                    {"--rel-tol", "X", "tolerance test: relative part (default 0.05)"},
                    {"--max-fail", "F", "tolerance test: allowed failing fraction (default 0.01)"},
                    {"--diff-out", "FILE", "write |A - B| per pixel-channel (.exr, .pfm or .png)"},
                    {"--quiet", "", "print only the verdict line"},
                },
                {"A", "B"}, 2, 2);
    if (!cmd.parse(argc, argv, first)) return k_exit_ok;
    CompareOptions o;
    o.alpha = cmd.get_double("--alpha", 0.01, 1e-12, 0.5);
    o.min_pass_fraction = cmd.get_double("--min-pass", 0.9975, 0.0, 1.0);
    o.block = int(cmd.get_int("--block", 8, 0, 1 << 20));
    o.abs_tol = cmd.get_double("--abs-tol", 1e-3, 0.0, 1e30);
    o.rel_tol = cmd.get_double("--rel-tol", 0.05, 0.0, 1e30);
    o.max_fail_fraction = cmd.get_double("--max-fail", 0.01, 0.0, 1.0);
    if (cmd.has("--diff-out")) (void)image_format_from_path(cmd.get("--diff-out"));
    Image a = read_image(cmd.positionals()[0]);
    Image b = read_image(cmd.positionals()[1]);
    Image var_a, var_b;
    if (cmd.has("--var-a")) var_a = read_image(cmd.get("--var-a")), o.var_a = &var_a;
    if (cmd.has("--var-b")) var_b = read_image(cmd.get("--var-b")), o.var_b = &var_b;
    if (a.width != b.width || a.height != b.height)
        throw Error(cmd.positionals()[0] + ": size " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                    " differs from " + cmd.positionals()[1] + " (" + std::to_string(b.width) + "x" +
                    std::to_string(b.height) + ")");
    for (auto [img, name] : {std::pair{&var_a, "--var-a"}, std::pair{&var_b, "--var-b"}})
        if (img->width && (img->width != a.width || img->height != a.height))
            throw Error(cmd.get(name) + ": variance image size differs from the images");
    CompareResult r = compare_images(a, b, o);
    if (cmd.has("--diff-out")) write_image(cmd.get("--diff-out"), difference_image(a, b), ToneMapper::linear, 0.0f);
    if (cmd.has("--quiet")) std::printf("%s\n", r.match ? "MATCH" : "DIFFERENT");
    else std::fputs(r.report().c_str(), stdout);
    return r.match ? k_exit_ok : k_exit_failure;
}

}  // namespace snell::app
