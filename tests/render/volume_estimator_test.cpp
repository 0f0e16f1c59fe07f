// walter's two volume estimators converge to the same image (docs/volume_estimator.md): `integrate` (each root
// followed along the eye segment and its piece integrated, 4 anchors, both Fresnel branches at the first boundary
// event) against `sample` as round 1 ran it, by the image-mean z-test (paired where the reference is an integrating
// render of the same seed) and 8×8 block z-tests, each with a power floor: the same test must fail on `integrate`
// scaled by a known bias.
#include "cpu/cpu_renderer.h"
#include "scene/gltf_loader.h"
#include "tests/support/image_stats.h"
#include "tests/support/render_compare.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

namespace snell {

namespace {

/// What integrate is compared with.
enum class Reference {
    sample,      ///< round-1 `sample`, 4× the samples
    one_anchor,  ///< integrate with one anchor and no split
    no_chains,   ///< integrate without fold chains (the default), against integrate with them (--fold-chains)
    no_search,   ///< integrate without the curve search, against integrate with it (the CPU command line's default)
};

struct Case {
    const char* scene;
    int size;
    uint32_t spp;
    double bias;      ///< a render scaled by 1 + bias must fail the mean test (the power floor)
    bool block_test;  ///< also 8×8 blocks (off where heavy tails make the per-block variances unreliable)
    Reference reference;
    double noise_ratio =
        0;  ///< no_search: the search's two-seed noise must be below this share of the other's (0: no check)
    bool mean_test = true;  ///< compare the means (off where the reference's tail leaves the test without power)
};

/// The render under test: integrate as the bench runs it (4 anchors sharing pieces, both Fresnel branches at the
/// first boundary event, no fold chains), with fold chains (`--fold-chains`, the no_chains case) or with the curve
/// search (the no_search case).
RenderResult render_integrate(const Scene& scene, const Case& c, uint32_t seed, bool fold_chains = false,
                              bool curve_search = false) {
    RenderSettings s;
    s.width = s.height = c.size;
    s.spp = c.spp;
    s.seed = seed;
    s.volume_estimator = VolumeEstimator::integrate;
    s.anchors = 4, s.split_depth = 1;
    s.fold_chains = fold_chains;
    s.curve_search = curve_search;
    // The curve search's case as the command line renders it: Sobol samples (with independent ones the pixel's own
    // noise hides what the search removes: bumpy sphere 4.2% and 4.5% at 24², 128 spp).
    if (c.reference == Reference::no_search) s.sampler = Sampler::sobol;
    return cpu::CpuRenderer(scene, s).render();
}

/// The reference: `sample` exactly as round 1 ran it, with four times the samples (it is cheaper per sample and
/// heavier-tailed, its variance image the less reliable); or, where sample's tail makes even that unreliable,
/// integrate with one anchor and no split (what the 4 anchors' shared pieces and the split must reproduce); or
/// integrate without fold chains (what chaining a piece to its fold partner, and crediting the chain with the
/// probability of its whole t-range, must reproduce).
RenderResult render_reference(const Scene& scene, const Case& c, uint32_t seed) {
    if (c.reference == Reference::no_chains || c.reference == Reference::no_search)
        return render_integrate(scene, c, seed, false, false);
    RenderSettings s;
    s.width = s.height = c.size;
    s.seed = seed;
    if (c.reference == Reference::one_anchor) {
        s.spp = c.spp;
        s.volume_estimator = VolumeEstimator::integrate;
        s.anchors = 1;
    } else {
        s.spp = 4 * c.spp;
    }
    return cpu::CpuRenderer(scene, s).render();
}

class VolumeEstimators : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(VolumeEstimators, IntegrateAndSampleAgree) {
    const Case c = GetParam();
    Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + c.scene + ".glb");
    RenderResult s = render_reference(scene, c, 31);
    const bool search = c.reference == Reference::no_search;
    RenderResult i = render_integrate(scene, c, c.reference == Reference::sample ? 32 : 31,
                                      c.reference == Reference::no_chains, search);
    ASSERT_GT(i.stats.solver.pieces_traced, 0u);
    if (c.reference == Reference::no_chains) {
        ASSERT_GT(i.stats.solver.fold_partners, 0u) << "no chain was followed: the comparison tests nothing";
        EXPECT_EQ(i.stats.solver.chains_cut, 0u) << "chains cut at k_max_chain depend on their entry piece (bias)";
        ASSERT_EQ(s.stats.solver.fold_partners, 0u);
    }
    if (search) {
        ASSERT_GT(i.stats.solver.curve_pieces, 0u) << "the search traced nothing: the comparison tests nothing";
        ASSERT_EQ(s.stats.solver.curve_seeds, 0u);
        // What the search is for: the two-seed noise at equal spp. Measured at 24², 64 spp (seeds 31, 32): bumpy
        // sphere 8.0% without the search, 1.9% with it; sphere_1280 3.1% and 2.3%. The bound is
        // c.noise_ratio: it fails if the search stops finding the short pieces.
        const RenderResult s2 = render_reference(scene, c, 32), i2 = render_integrate(scene, c, 32, false, true);
        const double without = test::two_seed_noise(s.mean, s2.mean), with = test::two_seed_noise(i.mean, i2.mean);
        std::printf("  two-seed noise %.2f%% without the search, %.2f%% with it\n", 100 * without, 100 * with);
        if (c.noise_ratio > 0) {
            EXPECT_LT(with, c.noise_ratio * without);
        }
    }
    EXPECT_EQ(i.stats.solver.piece_ends[3], 0u) << "pieces cut by the node budget depend on their anchor (bias)";
    std::printf("%s: reference %.2fs, integrate %.2fs (quadrature error estimate %.2g)\n", c.scene, s.seconds,
                i.seconds, i.stats.piece_error / std::max(1e-300, i.stats.piece_integral));
    if (!c.mean_test) return;
    if (c.reference == Reference::sample) {
        const double z = test::mean_z(i.mean, i.variance, s.mean, s.variance);
        const double z_biased = test::mean_z(i.mean, i.variance, s.mean, s.variance, 1.0 + c.bias);
        std::printf("  mean z %.2f, with a %.1f%% bias %.2f\n", z, 100 * c.bias, z_biased);
        // 4σ: a false failure is a 6e-5 event. The power floor: the same test fails on a known bias.
        EXPECT_LT(std::abs(z), 4.0);
        EXPECT_GT(std::abs(z_biased), 4.0) << "the mean test has no power at this sample count";
    } else {
        // The integrating references render the same seed: pixel positions, eye chains and light points are the same
        // samples, so the means are compared paired (render_compare.h), 4 paired σ in every channel, with the power
        // to see c.bias (σ ≤ bias/7: bias − 4σ ≥ 3σ) and the control run.
        const test::PairedMean pm = test::compare_paired_means(i.mean, s.mean);
        const test::PairedMean biased = test::compare_paired_means(test::scaled(i.mean, 1.0 + c.bias), s.mean);
        std::printf("  %s\n", pm.report().c_str());
        EXPECT_TRUE(pm.within(0.0, 4.0)) << pm.report();
        EXPECT_LE(pm.max_relative_sigma(), c.bias / 7) << "the mean test has no power at this sample count";
        EXPECT_FALSE(biased.within(0.0, 4.0)) << "a " << 100 * c.bias << "% bias passes: " << biased.report();
    }
    if (!c.block_test) return;
    test::StatCompare blocks = test::compare_statistically(i.mean, i.variance, s.mean, s.variance, 8);
    EXPECT_EQ(blocks.failing, 0u) << blocks.report();
    // Power of the blocks: a 10% bias in one 8×8 block (local, invisible in the mean) must fail.
    Image local = i.mean;
    for (int y = 8; y < 16; ++y)
        for (int x = 8; x < 16; ++x) local.set(x, y, local.at(x, y) * 1.10f);
    EXPECT_GT(test::compare_statistically(local, i.variance, s.mean, s.variance, 8).failing, 0u)
        << "the block test has no power at this sample count";
}

// cuboctahedron: flat faces, pieces end at edges, the quadrature error estimate is ~5e-3: against sample, and a
// 1% bias must fail. bumpy_sphere: 9 680 shading-normal triangles with folds, where sample's noise is so
// heavy-tailed that its finite-sample mean sits low (measured at 24²: two sample renders of 1 024 spp 0.45% apart,
// 2.2 of their variance images' σ) and its variance image under-reports: the reference there is integrate with one
// anchor and no split at the same seed (the estimator itself is checked against brute force through folds in
// tests/solver/root_curve_test.cpp), compared paired, and a 1.5% bias must fail: the paired σ is 0.16–0.20% at 384
// spp (0.29% at 64: the tail is the anchors' discovery of tiny fold-bounded pieces, a dimension the two renders do
// not share), so 1% (σ ≤ 0.14%) would need ~800 spp. sphere_1280 (1 280 shading-normal triangles, a caustic
// inside) with and without fold chains: the same estimator and the same samples but for the chains, paired (σ
// 0.016% at 192 spp), and a 1% bias must fail (the first chain seeding, within 10⁻⁴ of the fold, moved the bumpy
// sphere's mean by +27%). The curve search (with Sobol samples, as the command line renders): on sphere_1280 paired
// against integrate without it (σ 0.04% at 64 spp, a 1% bias must fail); on the bumpy sphere its noise only (2.9%
// without it at 24², 64 spp, seeds 31 and 32, 0.8% with it; at 128 spp 23.7% against 2.4%, a spike of the reference
// deciding), because that reference's tail leaves a paired mean test without power (σ 1.2% at 128 spp): the search's
// mean on the bumpy sphere is checked along single eye lines against brute force (tests/solver/curve_search_test.cpp).
INSTANTIATE_TEST_SUITE_P(Scenes, VolumeEstimators,
                         ::testing::Values(Case{"cuboctahedron", 48, 160, 0.01, true, Reference::sample},
                                           Case{"bumpy_sphere", 24, 384, 0.015, false, Reference::one_anchor},
                                           Case{"sphere_1280", 24, 64, 0.01, false, Reference::no_chains},
                                           Case{"bumpy_sphere", 24, 64, 0.015, false, Reference::no_search, 0.5, false},
                                           Case{"sphere_1280", 24, 64, 0.01, false, Reference::no_search}),
                         [](const ::testing::TestParamInfo<Case>& p) {
                             return std::string(p.param.scene) +
                                    (p.param.reference == Reference::no_search ? "_curve_search" : "");
                         });

}  // namespace snell
