// The real `snell` executable (testing.md layer 6): outputs are valid with the requested size, sample count and
// metadata; bad arguments and bad files give one clear line and exit 2; the first Ctrl-C writes the partial
// image with its true spp and exits 130; a failed run never damages an existing output.
#include "core/image.h"
#include "tests/support/gltf_writer.h"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <fcntl.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <thread>
#include <vector>
#include <unistd.h>

namespace snell {

namespace {

const std::string k_snell = SNELL_EXECUTABLE;
const std::string k_assets = std::string(SNELL_SOURCE_DIR) + "/assets/";

struct CliRun {
    int code = -1;
    std::string out, err;
};

std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Runs `snell ARGS` through the shell, capturing stdout and stderr.
CliRun snell(const std::string& args) {
    static int counter = 0;
    std::string dir = test::make_temp_dir("cli-io");
    std::string o = dir + "/out" + std::to_string(counter), e = dir + "/err" + std::to_string(counter++);
    std::string cmd = k_snell + " " + args + " > " + o + " 2> " + e;
    int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(o), r.err = slurp(e);
    return r;
}

int lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

}  // namespace

TEST(Cli, HelpDocumentsEveryCommand) {
    CliRun r = snell("--help");
    EXPECT_EQ(r.code, 0);
    for (const char* c : {"view", "render", "info", "diff", "bench"}) EXPECT_NE(r.out.find(c), std::string::npos) << c;
    for (const char* c : {"view", "render", "info", "diff", "bench"}) {
        CliRun h = snell(std::string(c) + " --help");
        EXPECT_EQ(h.code, 0) << c;
        EXPECT_NE(h.out.find("usage: snell " + std::string(c)), std::string::npos) << c;
    }
    CliRun render_help = snell("render --help");
    for (const char* o : {"--backend", "--method", "--spp", "--size", "--seed", "--out", "--variance", "--light",
                          "--time-limit", "--oracle", "--stats", "--quiet"})
        EXPECT_NE(render_help.out.find(o), std::string::npos) << o;
}

TEST(Cli, InfoPrintsASummaryForEveryAsset) {
    for (const auto& e : std::filesystem::directory_iterator(k_assets)) {
        if (e.path().extension() != ".glb") continue;
        CliRun r = snell("info " + e.path().string());
        EXPECT_EQ(r.code, 0) << e.path() << r.err;
        for (const char* key : {"triangles:", "media:", "lights:", "camera:", "renderers will run:"})
            EXPECT_NE(r.out.find(key), std::string::npos) << e.path() << " lacks " << key;
    }
}

TEST(Cli, RenderWritesValidOutputsWithMetadata) {
    std::string dir = test::make_temp_dir("cli-render");
    CliRun r = snell("render " + k_assets + "cuboctahedron.glb --backend cpu --spp 3 --size 24x16 --seed 5 --out " +
                     dir + "/a.exr --variance " + dir + "/v.pfm --stats " + dir + "/s.json --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    Image a = read_image(dir + "/a.exr");
    EXPECT_EQ(a.width, 24);
    EXPECT_EQ(a.height, 16);
    EXPECT_EQ(a.metadata["snell.spp"], "3");
    EXPECT_EQ(a.metadata["snell.seed"], "5");
    EXPECT_EQ(a.metadata["snell.method"], "walter");
    EXPECT_EQ(a.metadata["snell.backend"], "cpu");
    EXPECT_NE(a.metadata["snell.scene"].find("cuboctahedron.glb"), std::string::npos);
    EXPECT_FALSE(a.metadata["snell.time_seconds"].empty());
    Image v = read_image(dir + "/v.pfm");
    EXPECT_EQ(v.width, 24);
    std::string stats = slurp(dir + "/s.json");
    for (const char* k : {"\"time_seconds\"", "\"samples_per_second\"", "\"receivers_queried\"",
                          "\"tree_nodes_visited\"", "\"triangles_culled\"", "\"roots_per_receiver\"",
                          "\"newton_1d_iterations\"", "\"uncertified_roots\"", "\"clamped_contributions\""})
        EXPECT_NE(stats.find(k), std::string::npos) << k;
    CliRun png = snell("render " + k_assets + "cuboctahedron.glb --backend cpu --spp 1 --size 8x8 --out " + dir +
                       "/a.png --quiet");
    ASSERT_EQ(png.code, 0) << png.err;
    EXPECT_EQ(read_image(dir + "/a.png").width, 8);
}

TEST(Cli, TheCurveSearchIsTheCpuIntegratorsDefaultAndSaysSo) {
    // On by default where integrate runs on the CPU, off with --no-curve-search; --stats says which and counts its
    // work, the EXR metadata says it too.
    std::string dir = test::make_temp_dir("cli-curve-search");
    for (bool off : {false, true}) {
        CliRun r = snell("render " + k_assets + "sphere_1280.glb --backend cpu --volume-estimator integrate --spp 1 " +
                         "--size 12x12 --out " + dir + "/a.exr --stats " + dir + "/s.json --quiet" +
                         (off ? " --no-curve-search" : ""));
        ASSERT_EQ(r.code, 0) << r.err;
        const std::string stats = slurp(dir + "/s.json");
        EXPECT_NE(stats.find(off ? "\"curve_search\": false" : "\"curve_search\": true"), std::string::npos) << stats;
        const bool seeds = stats.find("\"curve_seeds\": 0,") == std::string::npos;
        EXPECT_EQ(seeds, !off) << stats;
        EXPECT_EQ(read_image(dir + "/a.exr").metadata["snell.curve_search"], off ? "off" : "on");
    }
}

TEST(Cli, AFileWithoutALightGetsTheDefaultLight) {
    // The files people bring (Blender's and Khronos' test files) mostly have no light: each gets the default key
    // light, said by `info`, and renders something visible; --no-default-light leaves it unlit and exactly black.
    const std::string external = std::string(SNELL_SHARED_DIR) + "/assets-external/";
    const char* unlit[] = {"BlenderIO-AttenuationTest/16_volume.gltf",
                           "BlenderIO-Cube/01_cube.gltf",
                           "BlenderIO-IORTest/17_ior.gltf",
                           "BlenderIO-Sphere/01_sphere.gltf",
                           "BlenderIO-Suzanne/02_suzanne.gltf",
                           "BlenderIO-TransmissionTest/15_transmission.gltf",
                           "tinygltf-models/Cube/Cube.gltf"};
    std::string dir = test::make_temp_dir("cli-default-light");
    for (const char* rel : unlit) {
        SCOPED_TRACE(rel);
        const std::string path = external + rel;
        CliRun info = snell("info " + path);
        ASSERT_EQ(info.code, 0) << info.err;
        EXPECT_NE(info.out.find("lights: 1\n  'default light' default sphere"), std::string::npos) << info.out;
        EXPECT_NE(info.out.find("added the default light"), std::string::npos) << info.out;
        CliRun off = snell("info " + path + " --no-default-light");
        ASSERT_EQ(off.code, 0) << off.err;
        EXPECT_NE(off.out.find("lights: 0\n"), std::string::npos) << off.out;
        EXPECT_EQ(off.out.find("default"), std::string::npos) << off.out;
        const std::string render = "render " + path + " --backend cpu --spp 1 --size 32x32 --quiet --out ";
        CliRun lit = snell(render + dir + "/lit.exr");
        ASSERT_EQ(lit.code, 0) << lit.err;
        CliRun dark = snell(render + dir + "/dark.exr --no-default-light");
        ASSERT_EQ(dark.code, 0) << dark.err;
        // Lit: a visible image (the dimmest of these means is 0.0145, the Suzanne; 1e-3 is 1/15 of it). Unlit: no
        // light at all, so every pixel is exactly 0 (the negative control: the default light is what lights it).
        glm::dvec3 m = read_image(dir + "/lit.exr").mean();
        EXPECT_GT(m.x + m.y + m.z, 1e-3);
        EXPECT_EQ(read_image(dir + "/dark.exr").mean(), glm::dvec3(0.0));
    }
    // A file with a light keeps its own.
    CliRun teapot = snell("info " + k_assets + "teapot.glb");
    ASSERT_EQ(teapot.code, 0) << teapot.err;
    EXPECT_EQ(teapot.out.find("default"), std::string::npos) << teapot.out;
    for (const char* c : {"info", "render", "view"})
        EXPECT_NE(snell(std::string(c) + " --help").out.find("--no-default-light"), std::string::npos) << c;
}

TEST(Cli, BadArgumentsGiveOneLineAndExitTwo) {
    std::string dir = test::make_temp_dir("cli-bad");
    const std::string scene = k_assets + "cuboctahedron.glb --backend cpu --out " + dir + "/x.exr ";
    for (const std::string& args :
         {scene + "--spp 0", scene + "--spp lots", scene + "--size 0x4", scene + "--size 12", scene + "--bogus",
          scene + "--method magic", scene + "--light 1,2", scene + "--light 0,0,0", scene + "--time-limit -1",
          scene + "--fold-chains --no-fold-chains", std::string("render ") + dir + "/missing.glb",
          std::string("render"), std::string("frobnicate")}) {
        std::string full = args.rfind("render", 0) == 0 || args == "frobnicate" ? args : "render " + args;
        CliRun r = snell(full);
        EXPECT_EQ(r.code, 2) << full << ": " << r.err;
        EXPECT_EQ(lines(r.err), 1) << full << ": " << r.err;
        EXPECT_NE(r.err.find("error"), std::string::npos) << full;
    }
    CliRun ext = snell("render " + k_assets + "cuboctahedron.glb --backend cpu --out " + dir + "/x.bmp");
    EXPECT_EQ(ext.code, 2);
    EXPECT_NE(ext.err.find(".bmp"), std::string::npos) << ext.err;
    CliRun pt =
        snell("render " + k_assets + "cuboctahedron.glb --backend cpu --method pathtrace --out " + dir + "/x.exr");
    EXPECT_EQ(pt.code, 2);
    EXPECT_NE(pt.err.find("sphere light"), std::string::npos) << pt.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr"));  // nothing written by any failed run
}

TEST(Cli, BrokenSceneFileIsNamedAndNothingIsOverwritten) {
    std::string dir = test::make_temp_dir("cli-broken");
    std::ofstream(dir + "/broken.gltf") << "{ not json";
    std::ofstream(dir + "/good.exr") << "precious";
    CliRun r = snell("render " + dir + "/broken.gltf --backend cpu --out " + dir + "/good.exr");
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("broken.gltf"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(dir + "/good.exr"), "precious");
    CliRun info = snell("info " + dir + "/broken.gltf");
    EXPECT_EQ(info.code, 2);
}

TEST(Cli, FirstCtrlCWritesThePartialImageAndExits130) {
    std::string dir = test::make_temp_dir("cli-sigint");
    std::string out = dir + "/partial.exr";
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        int devnull = ::open("/dev/null", O_WRONLY);
        dup2(devnull, 2);
        std::string scene = k_assets + "teapot.glb";
        execl(k_snell.c_str(), k_snell.c_str(), "render", scene.c_str(), "--backend", "cpu", "--spp", "100000",
              "--size", "32x32", "--out", out.c_str(), (char*)nullptr);
        _exit(99);
    }
    // Wait until a few passes are done (the renderer needs well under a second per pass here), then interrupt.
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    ASSERT_TRUE(std::filesystem::exists(out));
    Image img = read_image(out);
    int spp = std::stoi(img.metadata["snell.spp"]);
    EXPECT_GT(spp, 0);
    EXPECT_LT(spp, 100000);
    EXPECT_EQ(img.metadata["snell.interrupted"], "true");
    EXPECT_EQ(img.metadata["snell.spp_requested"], "100000");
}

TEST(Cli, DiffExitCodes) {
    std::string dir = test::make_temp_dir("cli-diff");
    Image a(8, 8, 1.0f), b(8, 8, 1.0f), c(8, 8, 2.0f);
    write_image(dir + "/a.exr", a);
    write_image(dir + "/b.pfm", b);
    write_image(dir + "/c.exr", c);
    CliRun same = snell("diff " + dir + "/a.exr " + dir + "/b.pfm --diff-out " + dir + "/d.exr");
    EXPECT_EQ(same.code, 0) << same.out << same.err;
    EXPECT_NE(same.out.find("verdict: MATCH"), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(dir + "/d.exr"));
    CliRun differ = snell("diff " + dir + "/a.exr " + dir + "/c.exr");
    EXPECT_EQ(differ.code, 1);
    EXPECT_NE(differ.out.find("relative RMSE"), std::string::npos);
    EXPECT_NE(differ.out.find("max abs error"), std::string::npos);
    CliRun bad = snell("diff " + dir + "/a.exr " + dir + "/nothing.exr");
    EXPECT_EQ(bad.code, 2);
    Image small(4, 4, 1.0f);
    write_image(dir + "/s.exr", small);
    EXPECT_EQ(snell("diff " + dir + "/a.exr " + dir + "/s.exr").code, 2);
}

namespace {

// SNELL_SANITIZE builds every target, this test and snell alike, with ASan (GCC's macro, clang's feature).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool k_under_asan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool k_under_asan = true;
#else
constexpr bool k_under_asan = false;
#endif
#else
constexpr bool k_under_asan = false;
#endif

void put_u32(std::string& bytes, size_t at, uint32_t v, bool big_endian) {
    for (int i = 0; i < 4; ++i)
        bytes[at + size_t(i)] = char(big_endian ? (v >> (24 - 8 * i)) & 0xff : (v >> (8 * i)) & 0xff);
}

/// `good` with its header's width and height set to 1000000 (absurd: 12 TB as float RGB).
std::string with_absurd_size(const std::string& good, const std::string& ext) {
    std::string bad = good;
    if (ext == ".png") {
        put_u32(bad, 16, 1000000, true), put_u32(bad, 20, 1000000, true);  // IHDR after signature, length, type
    } else if (ext == ".exr") {
        const std::string window = std::string("dataWindow") + '\0' + "box2i" + '\0';
        const size_t box = good.find(window) + window.size() + 4;
        put_u32(bad, box + 8, 999999, false), put_u32(bad, box + 12, 999999, false);  // max_x, max_y
    } else {
        bad = "PF\n1000000 1000000\n-1.0\n" + good.substr(good.size() - 64);
    }
    return bad;
}

}  // namespace

TEST(Cli, DiffRefusesMalformedImagesWithOneLineAndExitTwo) {
    // Truncated, empty, absurd-dimension and corrupt files of each format, as either image or as a variance
    // image: exit 2, nothing on stdout, one line on stderr naming the file; in bounded time (`timeout`) and,
    // outside the sanitizers (which reserve terabytes of address space), bounded memory (`ulimit -v`).
    std::string dir = test::make_temp_dir("cli-diff-bad");
    const std::string bound = k_under_asan ? "timeout 60 " : "ulimit -v 4000000 && timeout 60 ";  // 4 GB
    for (const std::string ext : {".exr", ".pfm", ".png"}) {
        const std::string good_path = dir + "/good" + ext;
        write_image(good_path, Image(8, 8, 0.5f));
        const std::string good = slurp(good_path);
        std::string corrupt = good;  // every byte after the first 8 overwritten: magic intact, the rest garbage
        for (size_t i = 8; i < corrupt.size(); ++i) corrupt[i] = char(0xa5 ^ (i * 7));
        const std::vector<std::pair<std::string, std::string>> variants = {
            {"empty", ""},
            {"truncated", good.substr(0, good.size() / 2)},
            {"huge", with_absurd_size(good, ext)},
            {"corrupt", corrupt},
            {"header-only", good.substr(0, 40)}};
        for (const auto& [kind, bytes] : variants) {
            const std::string bad = dir + "/" + kind + ext;
            std::ofstream(bad, std::ios::binary) << bytes;
            for (const std::string& args :
                 {good_path + " " + bad, bad + " " + good_path,
                  good_path + " " + good_path + " --var-a " + good_path + " --var-b " + bad}) {
                CliRun r = snell("diff " + args + " < /dev/null");
                // Run again under the bounds: a shell-level failure (timeout 124, memory) shows as another code.
                int bounded =
                    std::system(("bash -c '" + bound + k_snell + " diff " + args + " > /dev/null 2>&1'").c_str());
                EXPECT_EQ(r.code, 2) << kind << ext << ": " << r.err;
                EXPECT_TRUE(WIFEXITED(bounded) && WEXITSTATUS(bounded) == 2) << kind << ext << " under " << bound;
                EXPECT_EQ(r.out, "") << kind << ext;
                EXPECT_EQ(lines(r.err), 1) << kind << ext << ": " << r.err;
                EXPECT_NE(r.err.find(bad), std::string::npos) << kind << ext << ": " << r.err;
                if (kind == "huge") {
                    EXPECT_NE(r.err.find("claims 1000000x1000000"), std::string::npos) << r.err;
                }
            }
        }
    }
}

TEST(Cli, DiffCatchesAHalfPercentMeanBiasThatNoPixelShows) {
    // Two CPU renders of the same scene with different seeds, with their --variance images, and the second
    // one again with a 0.5% bias (scaled by 1.005, its variance by 1.005²: a renderer 0.5% off everywhere).
    // The unbiased pair must MATCH; the biased pair must be DIFFERENT through the image-mean test, since the
    // bias is far below every pixel's Šidák limit.
    std::string dir = test::make_temp_dir("cli-diff-bias");
    for (int seed : {1, 2}) {
        std::string n = dir + "/r" + std::to_string(seed);
        CliRun r = snell("render " + k_assets +
                         "flat_slab.glb --backend cpu --volume-estimator integrate --spp 256 --size 32x32 --seed " +
                         std::to_string(seed) + " --out " + n + ".exr --variance " + n + "_var.exr --quiet");
        ASSERT_EQ(r.code, 0) << r.err;
    }
    Image b = read_image(dir + "/r2.exr"), vb = read_image(dir + "/r2_var.exr");
    Image va = read_image(dir + "/r1_var.exr");
    // The construction holds only if 0.5% of the mean is at least 5 standard errors of the mean difference
    // (measured with integrate: 6.1 at 256 spp; 64 spp gave 2.9). The estimator is pinned: `auto` picks sample on this
    // flat slab, whose point values are noisier here (4.8 standard errors at 256 spp), and the test is about diff.
    glm::dvec3 mean = b.mean(), var_sum(0.0);
    for (size_t i = 0; i < vb.rgb.size(); ++i) var_sum[int(i % 3)] += double(va.rgb[i]) + double(vb.rgb[i]);
    const double n = double(b.pixel_count());
    for (int k = 0; k < 3; ++k)
        ASSERT_GE(0.005 * mean[k], 5 * std::sqrt(var_sum[k]) / n) << "channel " << k << ": too noisy for 5σ";
    for (float& v : b.rgb) v *= 1.005f;
    for (float& v : vb.rgb) v *= 1.005f * 1.005f;
    write_image(dir + "/biased.exr", b);
    write_image(dir + "/biased_var.exr", vb);
    const std::string vars = " --var-a " + dir + "/r1_var.exr --var-b ";
    CliRun same = snell("diff " + dir + "/r1.exr " + dir + "/r2.exr" + vars + dir + "/r2_var.exr");
    EXPECT_EQ(same.code, 0) << same.out << same.err;
    EXPECT_NE(same.out.find("verdict: MATCH"), std::string::npos) << same.out;
    CliRun biased = snell("diff " + dir + "/r1.exr " + dir + "/biased.exr" + vars + dir + "/biased_var.exr");
    EXPECT_EQ(biased.code, 1) << biased.out << biased.err;
    EXPECT_NE(biased.out.find("verdict: DIFFERENT"), std::string::npos) << biased.out;
    // Each test reports its outcome: the per-pixel one passes, the image mean fails.
    EXPECT_NE(biased.out.find("pixel-channels (0.0000%): pass"), std::string::npos) << biased.out;
    EXPECT_NE(biased.out.find("image-mean test"), std::string::npos) << biased.out;
    EXPECT_NE(biased.out.find("(Sidak, 3 channels): FAIL"), std::string::npos) << biased.out;
    EXPECT_NE(biased.out.find("block z-test (8x8)"), std::string::npos) << biased.out;
    std::printf("%s", biased.out.c_str());
}

}  // namespace snell

namespace snell {

TEST(Cli, BenchQuickProducesWellFormedOutputs) {
    // The CI smoke run of the benchmark: only that every output exists and is well formed (benchmarks never
    // assert timings).
    std::string dir = test::make_temp_dir("bench");
    CliRun r = snell("bench --quick --out " + dir);
    ASSERT_EQ(r.code, 0) << r.err;
    std::string csv = slurp(dir + "/bench.csv");
    ASSERT_EQ(csv.rfind("scene,backend,method,variant,spp,seconds,samples_per_second,rel_rmse,one_minus_ssim\n", 0), 0u)
        << csv;
    int rows = 0, cpu_walter = 0;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        ++rows;
        EXPECT_EQ(std::count(line.begin(), line.end(), ','), 8) << line;
        if (line.find(",cpu,walter,sweep,") != std::string::npos) ++cpu_walter;
    }
    EXPECT_GT(rows, 10);
    EXPECT_GT(cpu_walter, 2);
    std::string md = slurp(dir + "/summary.md");
    for (const char* s :
         {"## cuboctahedron_sphere_light", "## glass_tile_sphere_light", "time to 1%", "ablations", "no hierarchy"})
        EXPECT_NE(md.find(s), std::string::npos) << s;
    EXPECT_TRUE(std::filesystem::exists(dir + "/cuboctahedron_sphere_light.svg"));
    EXPECT_NE(slurp(dir + "/cuboctahedron_sphere_light.svg").find("<polyline"), std::string::npos);
    // The reference's own noise is drawn: the floor that every curve flattens onto.
    EXPECT_NE(slurp(dir + "/cuboctahedron_sphere_light.svg").find("reference noise"), std::string::npos);
    // A second run reuses the cached references.
    CliRun again = snell("bench --quick --out " + dir + " --backends cpu --methods walter --no-ablations");
    EXPECT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(again.err.find("reference"), std::string::npos) << "the reference was rendered again:\n" << again.err;
}

}  // namespace snell
