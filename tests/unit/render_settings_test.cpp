// settings_problem (settings/render_settings.h), the one check of render settings against a scene and backend that
// both renderers' constructors and the command line rely on: what each backend refuses, with its one-line reason.
#include "scene/gltf_loader.h"
#include "settings/render_settings.h"

#include <gtest/gtest.h>

namespace snell {

namespace {

Scene scene(const char* name) { return load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/" + name + ".glb"); }

}  // namespace

TEST(RenderSettingsCheck, TheDefaultsRunOnBothBackends) {
    const Scene s = scene("cuboctahedron");
    RenderSettings rs;
    EXPECT_EQ(settings_problem(s, rs, Backend::cpu), "");
    EXPECT_EQ(settings_problem(s, rs, Backend::vulkan), "");
}

TEST(RenderSettingsCheck, WhatOnlyTheCpuRunsIsRefusedOnVulkanWithItsReason) {
    const Scene s = scene("cuboctahedron");
    auto vulkan_only_refuses = [&](const RenderSettings& rs, const std::string& words) {
        EXPECT_EQ(settings_problem(s, rs, Backend::cpu), "") << words;
        const std::string why = settings_problem(s, rs, Backend::vulkan);
        EXPECT_NE(why.find(words), std::string::npos) << why;
        EXPECT_EQ(why.find('\n'), std::string::npos) << "one line: " << why;
    };
    RenderSettings rs;
    rs.solver.oracle = solver::Oracle::guaranteed;
    vulkan_only_refuses(rs, "guaranteed (Krawczyk) oracle runs on the CPU only");
    rs = RenderSettings{};
    rs.split_depth = 4;
    vulkan_only_refuses(rs, "--split-depth above 3");
    rs.split_depth = 3;
    EXPECT_EQ(settings_problem(s, rs, Backend::vulkan), "") << "the stack holds 3";
    rs = RenderSettings{};
    rs.solver.cull_spindle = false;
    vulkan_only_refuses(rs, "culling ablations");
    rs = RenderSettings{};
    rs.volume_estimator = VolumeEstimator::integrate, rs.anchors = 65;
    vulkan_only_refuses(rs, "--anchors above 64");
    rs.anchors = 64;
    EXPECT_EQ(settings_problem(s, rs, Backend::vulkan), "");
    rs = RenderSettings{};
    rs.volume_estimator = VolumeEstimator::automatic;
    vulkan_only_refuses(rs, "'auto' must be resolved");
    rs = RenderSettings{};
    rs.solver.heuristic_depth = SNELL_HEURISTIC_DEPTH + 1;  // the GLSL stack is sized for the compiled D_H
    vulkan_only_refuses(rs, "compiled with D_H = 3");
    rs = RenderSettings{};
    rs.solver.heuristic_kappa = 0.5;
    vulkan_only_refuses(rs, "kappa_H = 0.25");
}

TEST(RenderSettingsCheck, PathtraceWithoutASphereLightIsRefusedOnBothNamingTheFile) {
    RenderSettings rs;
    rs.method = Method::pathtrace;
    const Scene point = scene("cuboctahedron"), sphere = scene("cuboctahedron_sphere_light");
    for (Backend b : {Backend::cpu, Backend::vulkan}) {
        const std::string why = settings_problem(point, rs, b);
        EXPECT_NE(why.find("pathtrace needs a sphere light"), std::string::npos) << backend_name(b) << ": " << why;
        EXPECT_NE(why.find("cuboctahedron.glb"), std::string::npos) << why;
        EXPECT_EQ(settings_problem(sphere, rs, b), "") << backend_name(b);
    }
}

}  // namespace snell
