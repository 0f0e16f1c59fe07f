// The viewer under Xvfb (testing.md layer 6, issue 5): it opens, presents frames, reacts to scripted camera
// and light moves, resizes and minimises without crashing, reports no validation-layer message (synchronisation
// validation on the resize path, leaks at teardown included, with a negative control), keeps its
// memory bounded while the light moves, and its screenshot matches a headless render of the same view
// statistically. Gated on a display (xvfb-run, installed by setup.sh). A machine with no Vulkan at all skips,
// saying why, unless SNELL_REQUIRE_VULKAN=1 (CI), where every viewer test then fails; a Vulkan that is
// present but fails never skips.
#include "core/image.h"
#include "tests/support/gltf_writer.h"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace snell {

namespace {

const std::string k_snell = SNELL_EXECUTABLE;
const std::string k_assets = std::string(SNELL_SOURCE_DIR) + "/assets/";

bool have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

bool vulkan_required() {
    const char* env = std::getenv("SNELL_REQUIRE_VULKAN");
    return env && std::string(env) == "1";
}

/// Why this machine has no Vulkan at all, or "" when it has one (or when SNELL_REQUIRE_VULKAN=1 makes it
/// moot). This binary links no Vulkan, so the executable says: a tiny render whose only accepted excuses are
/// the two errors of renderer/gpu/vk_context.cpp for a missing driver or device. A render that fails for any
/// other reason (a pipeline, a validation layer) is no excuse: the viewer tests then run and fail.
std::string vulkan_absence() {
    static const std::string cached = [] {
        if (vulkan_required()) return std::string();
        std::string dir = test::make_temp_dir("viewer-vk-probe");
        std::string cmd = k_snell + " render " + k_assets + "flat_slab.glb --spp 1 --size 4x4 --out " + dir +
                          "/probe.exr --quiet > /dev/null 2> " + dir + "/err";
        if (std::system(cmd.c_str()) == 0) return std::string();
        std::ifstream f(dir + "/err");
        std::string err((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        const char* excuses[] = {"cannot create a Vulkan 1.2 instance",
                                 "no Vulkan 1.2 device with a compute queue"};
        for (const char* excuse : excuses)
            if (err.find(excuse) != std::string::npos) return err.substr(0, err.find('\n'));
        return std::string();
    }();
    return cached;
}

#define REQUIRE_VIEWER()                                                                \
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (./setup.sh)";        \
    if (!vulkan_absence().empty())                                                      \
        GTEST_SKIP() << "no Vulkan on this machine (" << vulkan_absence() << "); "     \
                     << "set SNELL_REQUIRE_VULKAN=1 to fail instead"

/// Runs `snell view ARGS` under a fresh Xvfb server; returns the exit code, stderr in `err`.
int view(const std::string& args, std::string& err, const std::string& env = "") {
    std::string dir = test::make_temp_dir("viewer");
    std::string cmd = "xvfb-run -a -s '-screen 0 1024x768x24' env " + env + " " + k_snell + " view " + args + " > " + dir +
                      "/out 2> " + dir + "/err";
    int status = std::system(cmd.c_str());
    std::ifstream f(dir + "/err");
    err.assign((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string write_script(const std::string& dir, const std::string& text) {
    std::string p = dir + "/script.txt";
    std::ofstream(p) << text;
    return p;
}

} // namespace

TEST(Viewer, WithoutADisplayItPointsToRender) {
    std::string dir = test::make_temp_dir("viewer-nodisplay");
    std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY " + k_snell + " view " + k_assets + "teapot.glb > /dev/null 2> " + dir + "/err";
    int status = std::system(cmd.c_str());
    std::ifstream f(dir + "/err");
    std::string err((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_EQ(WEXITSTATUS(status), 2) << err;
    EXPECT_NE(err.find("snell render"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST(Viewer, ScriptedSessionMovesCameraAndLightAndSavesScreenshots) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-script");
    std::string script = write_script(dir, "frames 2\norbit 30 10\nframes 2\nlight-drag 25 -15\nframes 2\nzoom 1\npan 5 5\n"
                                           "light-push 1\nframes 2\ncompare split\nframes 3\nscreenshot " + dir + "/split.png\n"
                                           "compare toggle\nframes 2\ncompare off\nmethod naive\nframes 2\nmethod walter\n"
                                           "frames 2\nscreenshot " + dir + "/end.exr\n");
    std::string err;
    int rc = view(k_assets + "glass_tile.glb --size 160x120 --script " + script + " --frames 1", err, "SNELL_VK_VALIDATION=1");
    EXPECT_EQ(rc, 0) << err;
    EXPECT_EQ(err.find("validation:"), std::string::npos) << err;  // any validation-layer message fails the run
    Image split = read_image(dir + "/split.png");
    EXPECT_EQ(split.width, 160);
    EXPECT_EQ(split.height, 120);
    Image end = read_image(dir + "/end.exr");
    EXPECT_GT(std::stoi(end.metadata["snell.spp"]), 0);
    double sum = 0;
    for (float v : end.rgb) sum += v;
    EXPECT_GT(sum, 0.0);
}

namespace {

/// A short session through the swapchain's resize, minimise and restore paths.
std::string resize_script(const std::string& dir) {
    return write_script(dir, "frames 2\nresize 200 150\nframes 2\nminimize\nframes 3\nrestore\nframes 2\n"
                             "resize 96 96\nframes 2\nscreenshot " + dir + "/small.png\n");
}

} // namespace

TEST(Viewer, ResizeAndMinimiseDoNotCrash) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-resize");
    std::string script = resize_script(dir);
    std::string err;
    // Under the validation layer with synchronisation validation (swapchain re-creation, image layout transitions
    // and present are where this path can go wrong): any message, including the leaks reported when the device
    // and instance are destroyed, reaches stderr (renderer/gpu/vk_context.cpp) and fails the run.
    EXPECT_EQ(view(k_assets + "cuboctahedron.glb --size 128x128 --script " + script + " --frames 1", err, "SNELL_VK_VALIDATION=sync"), 0)
        << err;
    EXPECT_EQ(err.find("validation:"), std::string::npos) << err;
    Image small = read_image(dir + "/small.png");
    EXPECT_EQ(small.width, 96);
    EXPECT_EQ(small.height, 96);
}

TEST(Viewer, ValidationCheckSeesALeakReportedAtDeviceDestruction) {
    // The negative control of the check above: SNELL_VK_TEST_LEAK=1 makes the context leak one fence, which the
    // layer reports only inside vkDestroyDevice, after the viewer's own end-of-session check.
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-leak");
    std::string script = resize_script(dir);
    std::string err;
    view(k_assets + "cuboctahedron.glb --size 64x64 --script " + script + " --frames 1", err,
         "SNELL_VK_VALIDATION=1 SNELL_VK_TEST_LEAK=1");
    EXPECT_NE(err.find("validation:"), std::string::npos) << err;
    EXPECT_NE(err.find("VkFence"), std::string::npos) << err;
}

TEST(Viewer, ScreenshotMatchesAHeadlessRenderOfTheSameView) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-parity");
    // The light moves by script (an absolute position render --light can reproduce); the camera stays.
    // "spp 8" waits for eight samples per pixel however loaded the machine is (frames alone may not get there).
    std::string script = write_script(dir, "light 1.1 0.9 2.2\nframes 2\nspp 8\n");
    std::string err;
    ASSERT_EQ(view(k_assets + "cuboctahedron.glb --size 64x64 --script " + script + " --frames 1 --screenshot " + dir + "/view.exr", err), 0)
        << err;
    Image shown = read_image(dir + "/view.exr");
    int n_view = std::stoi(shown.metadata["snell.spp"]);
    ASSERT_GE(n_view, 8);
    std::string render = k_snell + " render " + k_assets + "cuboctahedron.glb --size 64x64 --spp 64 --seed 77 --light 1.1,0.9,2.2 --out " +
                         dir + "/ref.exr --variance " + dir + "/ref_var.exr --quiet";
    ASSERT_EQ(std::system(render.c_str()), 0);
    Image ref = read_image(dir + "/ref.exr"), var = read_image(dir + "/ref_var.exr");
    // The viewer's pixels hold n_view (or n_view + 1) samples of the same estimator: its variance is the
    // reference's per-sample variance (64·var) over n_view. Compare 4×4 block means with a Šidák z-test.
    int fail = 0, tests = 0;
    const int B = 4;
    for (int by = 0; by < 64 / B; ++by)
        for (int bx = 0; bx < 64 / B; ++bx)
            for (int k = 0; k < 3; ++k) {
                double a = 0, b = 0, v = 0;
                for (int y = by * B; y < (by + 1) * B; ++y)
                    for (int x = bx * B; x < (bx + 1) * B; ++x) {
                        a += shown.at(x, y)[k], b += ref.at(x, y)[k];
                        v += var.at(x, y)[k] * (1.0 + 64.0 / n_view);
                    }
                ++tests;
                double z = v > 0 ? std::abs(a - b) / std::sqrt(v) : (std::abs(a - b) > 1e-6 ? 1e9 : 0.0);
                if (z > 4.3) ++fail;  // Šidák two-sided limit for α = 0.01 over 768 block-channels
            }
    EXPECT_LE(fail, 1) << fail << " of " << tests << " blocks differ (viewer " << n_view << " spp)";
    glm::dvec3 ma = shown.mean(), mb = ref.mean();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ma[k] / mb[k], 1.0, 0.05);
}

TEST(Viewer, MemoryStaysBoundedWhileTheLightMoves) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-memory");
    // About two minutes of frames with the light dragged back and forth (each move restarts the accumulation).
    std::string text = "frames 20\n";
    for (int i = 0; i < 300; ++i) text += (i % 20 < 10 ? "light-drag 4 1\n" : "light-drag -4 -1\n") + std::string("frames 2\n");
    std::string script = write_script(dir, text);
    std::string log = dir + "/rss.txt";
    // Sample the viewer's resident set size once a second while it runs.
    std::string cmd = "xvfb-run -a -s '-screen 0 1024x768x24' sh -c '" + k_snell + " view " + k_assets +
                      "cuboctahedron.glb --size 128x128 --script " + script + " --frames 1 2> " + dir +
                      "/err & p=$!; while kill -0 $p 2>/dev/null; do grep VmRSS /proc/$p/status >> " + log +
                      " 2>/dev/null; sleep 1; done; wait $p'";
    int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 0);
    std::ifstream f(log);
    std::vector<double> rss;
    std::string key, unit;
    double kb;
    while (f >> key >> kb >> unit) rss.push_back(kb);
    ASSERT_GE(rss.size(), 10u) << "the run was too short to measure";
    // After the first quarter (driver and pipeline caches warm), growth must stay under 16 MB: a leak of one
    // image-sized buffer per light move (128² × 16 B = 256 KB, 300 moves) would be 75 MB.
    double early = rss[rss.size() / 4], late = rss.back();
    EXPECT_LT(late - early, 16 * 1024.0) << "RSS grew from " << early << " kB to " << late << " kB";
}

} // namespace snell
