// Stored baselines per backend class (testing.md layer 5d and "Baselines", issue 12 item 9): small float EXR renders
// with their variance images in tests/baselines/<class>/, regenerated only by the `regenerate-baselines` build target
// at high sample counts; each test renders a fast candidate with the Vulkan renderer and compares it per pixel with
// the baseline of its backend class; a missing baseline fails and writes the candidate. Minimal by design: three
// scenes (flat facets, shading normals on a tile, a closed mesh with inner reflections), 32×32 pixels.
#include "core/image.h"
#include "gpu/gpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/gpu_renderer_gate.h"
#include "tests/support/render_compare.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>

namespace snell {

namespace {

namespace fs = std::filesystem;

/// The scenes with a stored baseline.
const char* const k_baseline_scenes[] = {"cuboctahedron", "glass_tile", "flat_slab"};

constexpr int k_size = 32;                 ///< testing.md: baselines are at most 128×128
constexpr uint32_t k_baseline_spp = 4096;  ///< the regenerated baseline: its σ is ≤ 1/4 of the candidate's
/// The fast candidate (2–3 s per scene on lavapipe). At 64 spp the per-pixel variance estimate missed the glass
/// tile's rare bright paths: 3–9 of 3072 pixel-channels failed (max |z| 8.4) over 4 seeds; at 128 spp, seeds 7–12
/// fail at most 3 (one grey pixel, within the 0.25% allowed) with max |z| ≤ 6.8, and none on the other two scenes.
/// The flat slab takes 256, for the 1% control below (its mean's σ 0.14% at 128, 0.097% at 256; the glass tile's
/// 0.055% at 128).
uint32_t candidate_spp(const std::string& scene) { return scene == "flat_slab" ? 256 : 128; }

/// The relative bias the image-mean test must see (issue 12 item 5: 1%), and the negative control's bias. The
/// cuboctahedron keeps 3%: `sample`'s heavy-tailed fold spikes there leave a candidate's mean low by 0.3–0.4%
/// (2.2–2.4σ) at 384 and 640 spp against the 4096-spp baseline (measured), and its σ reaches 0.14% only at ~640 spp,
/// 5× the candidate's time; a 1% control there would pass or fail by that tail, not by the test's power.
double resolve(const std::string& scene) { return scene == "cuboctahedron" ? 0.03 : 0.01; }
/// The largest standard error of a channel's image mean, relative to it, at which the mean test is held to have the
/// power to see a bias of `resolve`: resolve − 4σ ≥ 3σ, so the scaled control fails the 4σ test unless the
/// candidate's own mean is more than 3σ low (p ≈ 0.001).
double mean_sigma_bound(const std::string& scene) { return resolve(scene) / 7; }

/// The backend class whose images may legitimately differ from another's (FMA contraction, sqrt and rcp precision:
/// platform.md): "lavapipe" for Mesa's software device, "gpu" for any other Vulkan device.
std::string backend_class(const std::string& device_name) {
    return device_name.find("llvmpipe") != std::string::npos ? "lavapipe" : "gpu";
}

bool regenerating() {
    const char* env = std::getenv("SNELL_REGENERATE_BASELINES");
    return env && std::string(env) == "1";
}

struct Render {
    Image mean, variance;
    std::string device;
};

/// The Vulkan renderer's image of `scene` at `spp` with the command line's defaults; false (with `why`) when no
/// renderer could be made.
bool render_gpu(const std::string& scene_name, uint32_t spp, uint32_t seed, Render& out, std::string& why) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + scene_name + ".glb");
    RenderSettings s;
    s.width = s.height = k_size;
    s.spp = spp;
    s.seed = seed;
    auto gpu = test::make_gpu(scene, s, why);
    if (!gpu) return false;
    RenderResult r = gpu->render();
    out.mean = r.mean, out.variance = r.variance, out.device = gpu->device_name();
    return true;
}

/// What checking a candidate against the baseline folder found.
struct BaselineCheck {
    bool missing = false;  ///< no baseline: the candidate was written to `candidate_dir`
    std::string candidate_dir;
    test::StatCompare z;  ///< the comparison, when the baseline exists
};

/// Compares `candidate` with `<dir>/<scene>.exr` and its `_var.exr`; when either is missing, writes the candidate
/// (both images) into the test output folder and reports it missing.
BaselineCheck check_baseline(const fs::path& dir, const std::string& scene, const Render& candidate) {
    BaselineCheck c;
    const fs::path mean = dir / (scene + ".exr"), var = dir / (scene + "_var.exr");
    if (!fs::exists(mean) || !fs::exists(var)) {
        c.missing = true;
        const char* env = std::getenv("SNELL_TEST_OUTPUT");
        fs::path root = env ? fs::path(env) : fs::temp_directory_path() / "snell-test-failures";
        fs::path out = root / "baseline-candidates" / dir.filename();
        fs::create_directories(out);
        write_image((out / (scene + ".exr")).string(), candidate.mean);
        write_image((out / (scene + "_var.exr")).string(), candidate.variance);
        c.candidate_dir = out.string();
        return c;
    }
    c.z = test::compare_statistically(candidate.mean, candidate.variance, read_image(mean.string()),
                                      read_image(var.string()), 1);
    return c;
}

/// The verdict: the per-pixel z-test (Šidák-corrected at α = 0.01 over every pixel-channel, both variances) passes
/// on at least 99.75% of pixel-channels, the layer-5c criterion (mitsuba3's), and every channel's image mean lies
/// within 4 standard errors of the baseline's: a regression of the image, not of one pixel, must show.
bool agrees(const test::StatCompare& z) {
    if (z.nonfinite > 0 || z.pass_fraction < 0.9975) return false;
    for (int k = 0; k < 3; ++k)
        if (std::abs(z.mean_a[k] - z.mean_b[k]) > 4 * z.mean_sigma[k]) return false;
    return true;
}

fs::path class_dir(const std::string& device) {
    return fs::path(SNELL_SOURCE_DIR) / "tests" / "baselines" / backend_class(device);
}

class GpuBaseline : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(GpuBaseline, CandidateMatchesTheStoredBaselineOfItsBackendClass) {
    const std::string scene = GetParam();
    std::string why;
    if (regenerating()) {
        // The `regenerate-baselines` target: a converged render replaces the stored one (review the diff).
        Render base;
        if (!render_gpu(scene, k_baseline_spp, 1, base, why)) SNELL_VULKAN_UNAVAILABLE(why);
        const fs::path dir = class_dir(base.device);
        fs::create_directories(dir);
        base.mean.metadata["snell:baseline"] = scene + ", " + std::to_string(k_baseline_spp) + " spp on " + base.device;
        write_image((dir / (scene + ".exr")).string(), base.mean);
        write_image((dir / (scene + "_var.exr")).string(), base.variance);
        std::printf("  wrote %s/%s.exr (%s)\n", dir.string().c_str(), scene.c_str(), base.device.c_str());
        return;
    }
    Render cand;
    if (!render_gpu(scene, candidate_spp(scene), 7, cand, why)) SNELL_VULKAN_UNAVAILABLE(why);
    BaselineCheck c = check_baseline(class_dir(cand.device), scene, cand);
    ASSERT_FALSE(c.missing) << "no " << backend_class(cand.device) << " baseline for " << scene << " (device "
                            << cand.device << "): the candidate is in " << c.candidate_dir
                            << "; run `cmake --build <build> --target regenerate-baselines` on this machine";
    std::printf("  %s on %s: %s\n", scene.c_str(), cand.device.c_str(), c.z.report().c_str());
    EXPECT_TRUE(agrees(c.z)) << scene << ": " << c.z.report();
    if (!agrees(c.z))
        test::write_failure_images("baseline_" + scene, cand.mean,
                                   read_image((class_dir(cand.device) / (scene + ".exr")).string()));
    // The negative control of the same comparison: the candidate too bright by `resolve` must not pass (its variance
    // scaled with it, so only the bias differs), and the image means' σ must be small enough for that to be a test.
    const double bias = resolve(scene);
    for (int k = 0; k < 3; ++k)
        EXPECT_LE(c.z.mean_sigma[k], mean_sigma_bound(scene) * c.z.mean_b[k])
            << scene << " channel " << k << ": the mean test cannot see a " << 100 * bias
            << "% bias (more samples needed)";
    Render biased = cand;
    biased.mean = test::scaled(cand.mean, 1 + bias),
    biased.variance = test::scaled(cand.variance, (1 + bias) * (1 + bias));
    EXPECT_FALSE(agrees(check_baseline(class_dir(cand.device), scene, biased).z))
        << scene << ": a " << 100 * bias << "% bias passes";
}

INSTANTIATE_TEST_SUITE_P(StoredBaselines, GpuBaseline, ::testing::ValuesIn(k_baseline_scenes),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

TEST(GpuBaselineControl, MissingBaselineFailsAndWritesTheCandidate) {
    if (regenerating()) GTEST_SKIP() << "regenerating";
    Render cand;
    std::string why;
    if (!render_gpu("cuboctahedron", 4, 7, cand, why)) SNELL_VULKAN_UNAVAILABLE(why);
    const fs::path empty = fs::temp_directory_path() / "snell-no-baselines" / "nowhere";
    fs::remove_all(empty);
    BaselineCheck c = check_baseline(empty, "cuboctahedron", cand);
    EXPECT_TRUE(c.missing);
    EXPECT_TRUE(fs::exists(fs::path(c.candidate_dir) / "cuboctahedron.exr"));
    EXPECT_TRUE(fs::exists(fs::path(c.candidate_dir) / "cuboctahedron_var.exr"));
}

}  // namespace snell
