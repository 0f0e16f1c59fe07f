// The `auto` volume estimator (cpu/volume_choice.h): its rule, the choice it makes on the committed scenes, and that
// the choice depends only on the scene, the view and the light — never on --seed, --spp, the image size's scale or
// the thread count — and that it is made the same way for the Vulkan path as inside the CPU renderer.
#include "cpu/cpu_renderer.h"
#include "cpu/volume_choice.h"
#include "scene/gltf_loader.h"

#include <gtest/gtest.h>

namespace snell {

namespace {

Scene scene_named(const char* name) { return load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + name + ".glb"); }

RenderSettings auto_settings() {
    RenderSettings s;
    s.width = s.height = 32;
    s.spp = 4;
    s.sampler = Sampler::sobol;
    s.split_depth = 1;
    s.volume_estimator = VolumeEstimator::automatic;
    return s;
}

}  // namespace

TEST(VolumeChoice, RuleFollowsTheFoldFraction) {
    VolumeEstimatorChoice c;
    EXPECT_EQ(cpu::volume_estimator_for(c), VolumeEstimator::sample) << "no piece: nothing to integrate";
    c.piece_ends = 1000;
    c.fold_ends = 0;
    EXPECT_EQ(cpu::volume_estimator_for(c), VolumeEstimator::sample);
    c.fold_ends = 249;
    EXPECT_EQ(cpu::volume_estimator_for(c), VolumeEstimator::sample);
    c.fold_ends = 250;
    EXPECT_EQ(cpu::volume_estimator_for(c), VolumeEstimator::integrate);
    c.fold_ends = 1000;
    EXPECT_EQ(cpu::volume_estimator_for(c), VolumeEstimator::integrate);
}

// The committed scenes on both sides of the rule: the smooth and bumpy shading-normal spheres (folds inside the
// medium, where `sample` spikes) integrate; flat-faceted objects (no folds) and the nearly flat glass tile and Pool
// sample. Each choice is checked against the measured fold fraction's side, not just the outcome.
TEST(VolumeChoice, CommittedScenesGetTheEstimatorTheirFoldsCallFor) {
    struct Want {
        const char* scene;
        VolumeEstimator estimator;
    };
    for (const Want& w :
         {Want{"bumpy_sphere", VolumeEstimator::integrate}, Want{"sphere_1280", VolumeEstimator::integrate},
          Want{"cuboctahedron", VolumeEstimator::sample}, Want{"teapot", VolumeEstimator::sample},
          Want{"glass_tile", VolumeEstimator::sample}, Want{"pool", VolumeEstimator::sample}}) {
        SCOPED_TRACE(w.scene);
        Scene scene = scene_named(w.scene);
        cpu::CpuRenderer r(scene, auto_settings());
        const RenderSettings& s = r.settings();
        EXPECT_EQ(s.volume_estimator, w.estimator);
        EXPECT_TRUE(s.volume_choice.automatic);
        ASSERT_GT(s.volume_choice.piece_ends, 100u) << "the pilot must see enough pieces to decide";
        double folds = double(s.volume_choice.fold_ends) / double(s.volume_choice.piece_ends);
        // Far from the threshold on these scenes (measured 0–0.074 and 0.64–0.66): a choice that sits near it would
        // flip under small changes and must be looked at, not waved through.
        if (w.estimator == VolumeEstimator::integrate) EXPECT_GT(folds, 2 * cpu::k_fold_fraction_for_integrate);
        else EXPECT_LT(folds, 0.5 * cpu::k_fold_fraction_for_integrate);
        // Everything else is passed through unchanged.
        EXPECT_EQ(s.width, 32);
        EXPECT_EQ(s.spp, 4u);
        EXPECT_EQ(s.split_depth, 1u);
    }
}

TEST(VolumeChoice, ChoiceIgnoresSeedSppScaleAndThreads) {
    Scene scene = scene_named("glass_tile");
    RenderSettings a = auto_settings();
    VolumeEstimatorChoice base = cpu::CpuRenderer(scene, a).settings().volume_choice;
    RenderSettings b = a;
    b.seed = 12345, b.spp = 64, b.width = b.height = 96, b.threads = 1;
    VolumeEstimatorChoice other = cpu::CpuRenderer(scene, b).settings().volume_choice;
    EXPECT_EQ(base.piece_ends, other.piece_ends);
    EXPECT_EQ(base.fold_ends, other.fold_ends);
}

TEST(VolumeChoice, VulkanPathResolvesAsTheCpuRendererDoes) {
    Scene scene = scene_named("sphere_1280");
    RenderSettings given = auto_settings();
    RenderSettings resolved = cpu::resolve_volume_estimator(scene, given);
    RenderSettings inside = cpu::CpuRenderer(scene, given).settings();
    EXPECT_EQ(resolved.volume_estimator, inside.volume_estimator);
    EXPECT_EQ(resolved.volume_choice.piece_ends, inside.volume_choice.piece_ends);
    EXPECT_EQ(resolved.volume_choice.fold_ends, inside.volume_choice.fold_ends);
    // Given estimators are left alone (no pilot).
    given.volume_estimator = VolumeEstimator::sample;
    RenderSettings kept = cpu::resolve_volume_estimator(scene, given);
    EXPECT_EQ(kept.volume_estimator, VolumeEstimator::sample);
    EXPECT_FALSE(kept.volume_choice.automatic);
}

TEST(VolumeChoice, OtherMethodsSampleWithoutAPilot) {
    Scene scene = scene_named("bumpy_sphere");
    RenderSettings s = auto_settings();
    s.method = Method::naive;
    const RenderSettings& r = cpu::CpuRenderer(scene, s).settings();
    EXPECT_EQ(r.volume_estimator, VolumeEstimator::sample);
    EXPECT_EQ(r.volume_choice.piece_ends, 0u);
}

}  // namespace snell
