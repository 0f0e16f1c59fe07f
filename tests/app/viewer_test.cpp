// The viewer under Xvfb (testing.md layer 6, issues 5 and 14): it opens, presents frames, reacts to scripted camera
// and light moves, resizes and minimises without crashing, reports no validation-layer message (synchronisation
// validation on the resize path, leaks at teardown included, with a negative control), keeps its
// memory bounded while the light moves, and its screenshot matches a headless render of the same view
// statistically; "spp N" waits for every image on screen, no frame shows a row not yet rendered, --frames stops a
// scripted run, a file without a light is lit by the default light, and Ctrl-drag turns a directional light (the
// overlay's light line, carried by the screenshot, says so). Gated on a display (xvfb-run, installed by setup.sh). A
// machine with no Vulkan at all skips, saying why, unless SNELL_REQUIRE_VULKAN=1 (CI), where every viewer test then
// fails; a Vulkan that is present but fails never skips.
#include "core/image.h"
#include "tests/support/gltf_writer.h"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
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
        const char* excuses[] = {"cannot create a Vulkan 1.2 instance", "no Vulkan 1.2 device with a compute queue"};
        for (const char* excuse : excuses)
            if (err.find(excuse) != std::string::npos) return err.substr(0, err.find('\n'));
        return std::string();
    }();
    return cached;
}

#define REQUIRE_VIEWER()                                                        \
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (./setup.sh)"; \
    if (!vulkan_absence().empty())                                              \
    GTEST_SKIP() << "no Vulkan on this machine (" << vulkan_absence() << "); "  \
                 << "set SNELL_REQUIRE_VULKAN=1 to fail instead"

/// Runs `snell view ARGS` under a fresh Xvfb server; returns the exit code, stderr in `err`.
int view(const std::string& args, std::string& err, const std::string& env = "") {
    std::string dir = test::make_temp_dir("viewer");
    std::string cmd = "xvfb-run -a -s '-screen 0 1024x768x24' env " + env + " " + k_snell + " view " + args + " > " +
                      dir + "/out 2> " + dir + "/err";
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

/// From the viewer's exit line "snell view: F frames in ... , S spp at WxH; ...": F and S (-1 when absent).
std::pair<int, int> exit_counts(const std::string& err) {
    std::smatch m;
    static const std::regex line("snell view: (\\d+) frames in [^\\n]*?, (\\d+) spp at");
    if (!std::regex_search(err, m, line)) return {-1, -1};
    return {std::stoi(m[1]), std::stoi(m[2])};
}

/// The "(...)" of "script line L: spp N reached (...)", or "" when the viewer printed no such line.
std::string spp_reached(const std::string& err, int line) {
    std::smatch m;
    std::regex re("script line " + std::to_string(line) + ": spp \\d+ reached \\(([^)]*)\\)");
    return std::regex_search(err, m, re) ? std::string(m[1]) : std::string();
}

/// The sample count "NAME K spp" in a spp_reached description, or -1 when NAME is not on screen.
int samples_of(const std::string& reached, const std::string& name) {
    std::smatch m;
    std::regex re(name + " (\\d+) spp");
    return std::regex_search(reached, m, re) ? std::stoi(m[1]) : -1;
}

}  // namespace

TEST(Viewer, WithoutADisplayItPointsToRender) {
    std::string dir = test::make_temp_dir("viewer-nodisplay");
    std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY " + k_snell + " view " + k_assets +
                      "teapot.glb > /dev/null 2> " + dir + "/err";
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
    std::string script =
        write_script(dir, "frames 2\norbit 30 10\nframes 2\nlight-drag 25 -15\nframes 2\nzoom 1\npan 5 5\n"
                          "light-push 1\nframes 2\ncompare split\nframes 3\nscreenshot " +
                              dir +
                              "/split.png\n"
                              "compare toggle\nframes 2\ncompare off\nmethod naive\nframes 2\nmethod walter\n"
                              "frames 2\nscreenshot " +
                              dir + "/end.exr\n");
    std::string err;
    int rc = view(k_assets + "glass_tile.glb --size 160x120 --script " + script, err, "SNELL_VK_VALIDATION=1");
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
                             "resize 96 96\nframes 2\nscreenshot " +
                                 dir + "/small.png\n");
}

}  // namespace

TEST(Viewer, ResizeAndMinimiseDoNotCrash) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-resize");
    std::string script = resize_script(dir);
    std::string err;
    // Under the validation layer with synchronisation validation (swapchain re-creation, image layout transitions
    // and present are where this path can go wrong): any message, including the leaks reported when the device
    // and instance are destroyed, reaches stderr (renderer/gpu/vk_context.cpp) and fails the run. (The script's
    // end stops the viewer.)
    EXPECT_EQ(view(k_assets + "cuboctahedron.glb --size 128x128 --script " + script, err, "SNELL_VK_VALIDATION=sync"),
              0)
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
    ASSERT_EQ(
        view(k_assets + "cuboctahedron.glb --size 64x64 --script " + script + " --screenshot " + dir + "/view.exr",
             err),
        0)
        << err;
    Image shown = read_image(dir + "/view.exr");
    int n_view = std::stoi(shown.metadata["snell.spp"]);
    ASSERT_GE(n_view, 8);
    std::string render = k_snell + " render " + k_assets +
                         "cuboctahedron.glb --size 64x64 --spp 64 --seed 77 --light 1.1,0.9,2.2 --out " + dir +
                         "/ref.exr --variance " + dir + "/ref_var.exr --quiet";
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

TEST(Viewer, SppWaitsForEveryImageOnScreen) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-spp");
    // Walter first reaches 2 samples; then the split puts a fresh naive image beside it, and "spp 2" must wait for
    // that one too (it returned at once: walter already had 2, and the screenshot showed the naive half's unrendered
    // rows); in toggle mode only the naive image is on screen, and its count is what "spp 3" waits for.
    std::string script = write_script(dir, "spp 2\ncompare split\nspp 2\nscreenshot " + dir +
                                               "/split.png\n"
                                               "compare toggle\nspp 3\n");
    std::string err;
    // --frames 600 (about 40 times what the script needs here) turns a wait that never ends into a failure below.
    ASSERT_EQ(
        view(k_assets + "glass_tile.glb --size 96x64 --frames 600 --script " + script, err, "SNELL_VK_VALIDATION=1"), 0)
        << err;
    EXPECT_EQ(err.find("validation:"), std::string::npos) << err;
    const std::string first = spp_reached(err, 1), split = spp_reached(err, 3), toggle = spp_reached(err, 6);
    ASSERT_FALSE(first.empty() || split.empty()) << err;
    EXPECT_GE(samples_of(first, "walter"), 2) << first;
    EXPECT_EQ(samples_of(first, "naive"), -1) << first;
    EXPECT_GE(samples_of(split, "walter"), 2) << split;
    EXPECT_GE(samples_of(split, "naive"), 2) << split;  // the bug: "naive 0 spp"
    ASSERT_FALSE(toggle.empty()) << err;
    EXPECT_EQ(samples_of(toggle, "walter"), -1) << toggle;
    EXPECT_GE(samples_of(toggle, "naive"), 3) << toggle;
    EXPECT_EQ(read_image(dir + "/split.png").width, 96);
}

TEST(Viewer, NoFrameShowsRowsNotYetRendered) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-rows");
    // A lit wall fills the view, so every row of a rendered image has lit pixels; a row not rendered yet would be
    // black (a fresh accumulation holds zeros). One frame of the shortest budget (5 ms) covers a few rows of the
    // first pass: the frame must show those rows, repeated, and no black row.
    test::TestScene sc;
    sc.meshes.push_back(test::box_mesh({-50, -50, -3}, {50, 50, -2}));
    test::TestMaterial wall;
    wall.name = "wall";
    wall.albedo = {0.8, 0.8, 0.8};
    sc.materials.push_back(wall);
    test::TestNode n;
    n.name = "wall", n.mesh = 0, n.material = 0;
    sc.nodes.push_back(n);
    test::TestNode light;
    light.name = "light", light.translation = {0.5, 0.3, 4.0}, light.light = 0;
    sc.nodes.push_back(light);
    test::TestNode cam;
    cam.name = "camera", cam.translation = {0, 0, 6}, cam.camera = true;
    sc.nodes.push_back(cam);
    sc.lights.push_back({});
    std::string scene = test::write_gltf(sc, dir);
    std::string err;
    ASSERT_EQ(view(scene + " --size 320x240 --frames 1 --frame-budget 5 --screenshot " + dir + "/first.png", err,
                   "SNELL_VK_VALIDATION=1"),
              0)
        << err;
    EXPECT_EQ(err.find("validation:"), std::string::npos) << err;
    auto [frames, spp] = exit_counts(err);
    ASSERT_EQ(frames, 1) << err;
    // Only a frame in the middle of the first pass can show unrendered rows: on a device fast enough to finish a
    // 320x240 pass in one 5 ms frame there is nothing to check.
    if (spp > 0) GTEST_SKIP() << "the first pass finished within one frame on this device";
    Image shown = read_image(dir + "/first.png");
    ASSERT_EQ(shown.height, 240);
    int black_rows = 0;
    for (int y = 0; y < shown.height; ++y) {
        bool black = true;
        for (int x = 0; x < shown.width && black; ++x) black = shown.at(x, y) == glm::vec3(0.0f);
        black_rows += black;
    }
    EXPECT_EQ(black_rows, 0) << "of " << shown.height << " rows, after one frame of the first pass";
    // The frame is the finished rows repeated: on this smoothly lit wall its mean is that of the whole image (a
    // headless render of it) to a few percent (measured 0.5%: a shown row is a copy of one at most ~10 rows away),
    // where a frame of a few rows among black ones would have a twentieth of it.
    ASSERT_EQ(
        std::system(
            (k_snell + " render " + scene + " --size 320x240 --spp 1 --quiet --out " + dir + "/full.png").c_str()),
        0);
    const double full = read_image(dir + "/full.png").mean().x;
    EXPECT_NEAR(shown.mean().x / full, 1.0, 0.05) << "frame mean " << shown.mean().x << ", full image " << full;
}

namespace {

/// The direction "along (x, y, z)" of light 0 in a viewer screenshot's snell.lights metadata; false when absent.
bool light0_direction(const Image& shot, glm::dvec3& d) {
    std::smatch m;
    static const std::regex re("^light 0 [^;]*along \\(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\\)");
    auto it = shot.metadata.find("snell.lights");
    if (it == shot.metadata.end() || !std::regex_search(it->second, m, re)) return false;
    d = glm::dvec3(std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
    return true;
}

}  // namespace

TEST(Viewer, CtrlDragTurnsADirectionalLight) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-sun");
    // The glass box under a sun shining straight down the camera's view axis (the light node's −Z); light-drag is
    // Ctrl-drag. 30 pixels right on a 96-pixel viewport turn ω_L (towards the sun) by 30·π/96 towards the camera's
    // right (+x), so the direction of travel, (0, 0, −1), leans to −x.
    test::TestScene sc = test::glass_box_scene();
    sc.lights[0].type = "directional";
    std::string scene = test::write_gltf(sc, dir);
    std::string script = write_script(dir, "frames 2\nscreenshot " + dir +
                                               "/before.exr\nlight-drag 30 0\nframes 2\n"
                                               "screenshot " +
                                               dir + "/after.exr\n");
    std::string err;
    ASSERT_EQ(view(scene + " --size 96x96 --script " + script, err, "SNELL_VK_VALIDATION=1"), 0) << err;
    EXPECT_EQ(err.find("validation:"), std::string::npos) << err;
    Image before = read_image(dir + "/before.exr"), after = read_image(dir + "/after.exr");
    // The overlay's light line, which the screenshot carries: the kind, the direction, and what Ctrl-drag does.
    EXPECT_NE(before.metadata["snell.lights"].find("directional, along"), std::string::npos)
        << before.metadata["snell.lights"];
    EXPECT_NE(before.metadata["snell.lights"].find("Ctrl-drag turns it"), std::string::npos)
        << before.metadata["snell.lights"];
    glm::dvec3 d0, d1;
    ASSERT_TRUE(light0_direction(before, d0)) << before.metadata["snell.lights"];
    ASSERT_TRUE(light0_direction(after, d1)) << after.metadata["snell.lights"];
    EXPECT_NEAR(d0.z, -1.0, 1e-3);  // three decimals in the overlay line
    const double turn = 30 * 3.14159265358979 / 96;
    EXPECT_NEAR(d1.x, -std::sin(turn), 2e-3);
    EXPECT_NEAR(d1.y, 0.0, 2e-3);
    EXPECT_NEAR(d1.z, -std::cos(turn), 2e-3);
    EXPECT_GT(std::stoi(after.metadata["snell.spp"]), 0);
    EXPECT_GT(after.mean().x, 0.0);
}

TEST(Viewer, FramesStopsAScriptedRun) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-frames");
    // --frames 5 stops the viewer in the middle of a script that would run 400 frames (it used to run the whole
    // script: 1 625 frames for --frames 100); the screenshot after them is never taken.
    std::string script = write_script(dir, "frames 400\nscreenshot " + dir + "/never.png\n");
    std::string err;
    ASSERT_EQ(view(k_assets + "cuboctahedron.glb --size 64x64 --frame-budget 5 --frames 5 --script " + script, err), 0)
        << err;
    EXPECT_EQ(exit_counts(err).first, 5) << err;
    EXPECT_NE(err.find("stopped after 5 frames (--frames) before the script's end"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/never.png"));
    // The script's end stops the viewer too: "frames 3" and nothing else is about as many frames, far below the
    // --frames 100 that would stop a viewer that ran on.
    std::string short_script = write_script(dir, "frames 3\n");
    ASSERT_EQ(
        view(k_assets + "cuboctahedron.glb --size 64x64 --frame-budget 5 --frames 100 --script " + short_script, err),
        0)
        << err;
    int frames = exit_counts(err).first;
    EXPECT_GE(frames, 3) << err;
    EXPECT_LE(frames, 5) << err;
}

TEST(Viewer, AFileWithoutALightIsLitByTheDefaultLight) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-default-light");
    const std::string sphere = std::string(SNELL_SHARED_DIR) + "/assets-external/BlenderIO-Sphere/01_sphere.gltf";
    std::string err;
    std::string lit = write_script(dir, "spp 2\nscreenshot " + dir + "/lit.png\n");
    ASSERT_EQ(view(sphere + " --size 64x64 --script " + lit, err, "SNELL_VK_VALIDATION=1"), 0) << err;
    EXPECT_EQ(err.find("validation:"), std::string::npos) << err;
    EXPECT_NE(err.find("added the default light"), std::string::npos) << err;
    // The sphere fills about a third of the frame; lit, the image mean is well above 8-bit black (0.004).
    EXPECT_GT(read_image(dir + "/lit.png").mean().x, 0.02);
    std::string dark = write_script(dir, "spp 2\nscreenshot " + dir + "/dark.png\n");
    ASSERT_EQ(view(sphere + " --size 64x64 --no-default-light --script " + dark, err), 0) << err;
    EXPECT_EQ(read_image(dir + "/dark.png").mean(), glm::dvec3(0.0));  // no light at all: exactly black
}

TEST(Viewer, MemoryStaysBoundedWhileTheLightMoves) {
    REQUIRE_VIEWER();
    std::string dir = test::make_temp_dir("viewer-memory");
    // About two minutes of frames with the light dragged back and forth (each move restarts the accumulation).
    std::string text = "frames 20\n";
    for (int i = 0; i < 300; ++i)
        text += (i % 20 < 10 ? "light-drag 4 1\n" : "light-drag -4 -1\n") + std::string("frames 2\n");
    std::string script = write_script(dir, text);
    std::string log = dir + "/rss.txt";
    // Sample the viewer's resident set size once a second while it runs.
    std::string cmd = "xvfb-run -a -s '-screen 0 1024x768x24' sh -c '" + k_snell + " view " + k_assets +
                      "cuboctahedron.glb --size 128x128 --script " + script + " 2> " + dir +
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

}  // namespace snell
