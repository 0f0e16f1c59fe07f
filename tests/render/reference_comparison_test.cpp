// walter against independent references (testing.md layer 5b): the Mitsuba 3 peer reference of the cuboctahedron
// (../shared/peer-reference: different renderer, conventions and authors), and the brute-force pathtrace baseline
// of the same path space on every committed scene with a spherical light.
#include "core/image_compare.h"
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/render_compare.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

namespace snell {

namespace {

struct Rendered {
    Image mean, var;
    double seconds;
};

Rendered render(const Scene& scene, Method method, int w, int h, uint32_t spp, uint32_t seed) {
    RenderSettings s;
    s.width = w, s.height = h, s.spp = spp, s.seed = seed, s.method = method;
    cpu::CpuRenderer r(scene, s);
    RenderResult res = r.render();
    return {res.mean, res.variance, res.seconds};
}

}  // namespace

TEST(PeerReference, CuboctahedronMatchesMitsuba3) {
    // The peer reference's README: image mean within 2% (it agrees with a second Mitsuba integrator to ~1%) and
    // 8×8 block means within their combined noise. The reference's per-pixel variance of the mean comes from its
    // two independent halves: ((a − b)/2)².
    const std::string dir = std::string(SNELL_SHARED_DIR) + "/peer-reference/cuboctahedron/";
    Scene scene = load_scene(dir + "cuboctahedron.glb");
    Image ref = read_image(dir + "reference.exr");
    Image half_a = read_image(dir + "reference_half_a.exr"), half_b = read_image(dir + "reference_half_b.exr");
    ASSERT_EQ(ref.width, 128);
    Image ref_var(ref.width, ref.height);
    for (size_t i = 0; i < ref_var.rgb.size(); ++i) {
        double d = 0.5 * (double(half_a.rgb[i]) - double(half_b.rgb[i]));
        ref_var.rgb[i] = float(d * d);
    }
    Rendered r = render(scene, Method::walter, 128, 128, 256, 1);
    glm::dvec3 ours = r.mean.mean(), theirs = ref.mean();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ours[k] / theirs[k], 1.0, 0.02) << "channel " << k;
    test::StatCompare c = test::compare_statistically(r.mean, r.var, ref, ref_var, 8);
    std::printf("peer reference: mean ratio %.4f %.4f %.4f; %s\n", ours.x / theirs.x, ours.y / theirs.y,
                ours.z / theirs.z, c.report().c_str());
    // 768 block-channels: the Šidák limit makes a false failure of any block a 1% event; one failing block is
    // allowed because the reference's variance is itself estimated from only two halves (a χ² with 64 degrees of
    // freedom per block, 18% relative spread).
    EXPECT_LE(c.failing, 1u) << c.report();
    if (c.failing > 1) test::write_failure_images("peer_cuboctahedron", r.mean, ref);
}

/// walter versus pathtrace on one sphere-light scene at a CI-friendly size: per-channel image means agree within
/// 4 standard errors, and 4×4 block means pass a Šidák-corrected z-test (blocks, not pixels, because pathtrace's
/// per-pixel variance estimate is unreliable where a pixel saw only a few light hits). The mean test's power is
/// asserted (issue 12 item 5): each channel's σ ≤ resolve/7 of its mean, so a bias of `resolve` is ≥ 7σ, and walter's
/// image scaled by 1 + resolve fails the same test. The two methods share no samples, so σ is the independent one,
/// set by pathtrace's light hits: `resolve` is 1% where 4 096 pathtrace spp reach it (the glass tile only) and 6–20%
/// elsewhere, each scene's measured σ beside it — this comparison sees gross errors only; to see 1% on the others
/// pathtrace would need ~200× the samples (minutes per scene, beyond CI). The 1%-resolving checks of the radiometry
/// are the peer reference (2%, its own accuracy), AnalyticRadiance and the paired twin tests.
void walter_matches_pathtrace(const std::string& name, int size, uint32_t walter_spp, uint32_t path_spp,
                              double resolve) {
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + name + ".glb");
    Rendered w = render(scene, Method::walter, size, size, walter_spp, 3);
    Rendered p = render(scene, Method::pathtrace, size, size, path_spp, 4);
    test::StatCompare c = test::compare_statistically(w.mean, w.var, p.mean, p.var, 4);
    std::printf("%s: walter %.2fs pathtrace %.2fs; %s\n", name.c_str(), w.seconds, p.seconds, c.report().c_str());
    for (int k = 0; k < 3; ++k) {
        double diff = c.mean_a[k] - c.mean_b[k];
        EXPECT_LE(std::abs(diff), 4 * c.mean_sigma[k] + 1e-12 * std::abs(c.mean_b[k]))
            << name << " channel " << k << ": " << c.report();
        EXPECT_GT(c.mean_b[k], 0.0) << name << ": the path tracer saw no light";
    }
    EXPECT_EQ(c.failing, 0u) << name << ": " << c.report();
    bool control_fails = false;
    for (int k = 0; k < 3; ++k) {
        std::printf("  channel %d: ratio %.4f, σ %.3f%% of the mean\n", k, c.mean_a[k] / c.mean_b[k],
                    100 * c.mean_sigma[k] / c.mean_b[k]);
        EXPECT_LE(c.mean_sigma[k], resolve / 7 * c.mean_b[k])
            << name << " channel " << k << ": the mean test cannot see a " << 100 * resolve << "% bias";
        const double sigma_biased = (1 + resolve) * c.mean_sigma[k];  // an upper bound: walter's variance scaled
        control_fails = control_fails || std::abs((1 + resolve) * c.mean_a[k] - c.mean_b[k]) > 4 * sigma_biased;
    }
    EXPECT_TRUE(control_fails) << name << ": a " << 100 * resolve << "% bias passes the mean test";
    if (c.failing) test::write_failure_images("walter_vs_pathtrace_" + name, w.mean, p.mean);
}

// resolve: at least 7 of the image mean's measured σ (its largest channel, in each comment), rounded up.
// σ 2.1%
TEST(WalterVsPathtrace, Cuboctahedron) { walter_matches_pathtrace("cuboctahedron_sphere_light", 32, 64, 4096, 0.15); }
// σ 1.8%
TEST(WalterVsPathtrace, Teapot) { walter_matches_pathtrace("teapot_sphere_light", 32, 64, 4096, 0.15); }
// σ 0.14%
TEST(WalterVsPathtrace, GlassTile) { walter_matches_pathtrace("glass_tile_sphere_light", 32, 64, 4096, 0.01); }
// σ 0.78%
TEST(WalterVsPathtrace, Pool) { walter_matches_pathtrace("pool_sphere_light", 32, 64, 4096, 0.06); }
// σ 3.8%
TEST(WalterVsPathtrace, BumpySphere) { walter_matches_pathtrace("bumpy_sphere_sphere_light", 32, 64, 4096, 0.3); }
// σ 1.9%
TEST(WalterVsPathtrace, IndexMatchedBox) {
    walter_matches_pathtrace("index_matched_box_sphere_light", 32, 64, 4096, 0.15);
}
// σ 2.1%
TEST(WalterVsPathtrace, FlatSlab) { walter_matches_pathtrace("flat_slab_sphere_light", 32, 64, 4096, 0.15); }
// σ 2.1%
TEST(WalterVsPathtrace, Sphere1280) { walter_matches_pathtrace("sphere_1280_sphere_light", 32, 64, 4096, 0.15); }

}  // namespace snell
