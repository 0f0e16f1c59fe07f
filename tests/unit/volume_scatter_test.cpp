// KHR_materials_volume_scatter (the Khronos draft, glTF PR #2453): the multi-to-single-scatter albedo of the draft,
// a material that loads to the same medium as its converted SNELL_medium, SNELL_medium winning when both are given,
// and one-line errors naming the file and the element for every malformed value.
#include "core/error.h"
#include "scene/gltf_loader.h"
#include "scene/volume_scatter.h"
#include "tests/support/gltf_writer.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace snell {

namespace {

/// The draft's formula, transcribed here a second time from its README ("Multi-Scatter Albedo"), so that a typo in
/// either copy shows.
double draft_rho_ss(double m) {
    double t = 4.09712 + 4.20863 * m - std::sqrt(9.59217 + 41.6808 * m + 17.7126 * m * m);
    return 1.0 - t * t;
}

/// The glass box with its material's SNELL_medium replaced by `extensions` entries (merged over the transmission,
/// volume and ior it has), written to a fresh folder; returns the path.
std::string glass_box_with(const std::function<void(nlohmann::json& material_extensions)>& edit) {
    nlohmann::json doc = nlohmann::json::parse(test::to_gltf_json(test::glass_box_scene()));
    nlohmann::json& ext = doc["materials"][0]["extensions"];
    ext.erase("SNELL_medium");
    edit(ext);
    std::string path = test::make_temp_dir("volume-scatter") + "/scene.gltf";
    std::ofstream(path) << doc.dump();
    return path;
}

const glm::dvec3 k_color{0.9, 0.5, 0.2};         // attenuationColor
const double k_distance = 0.25;                  // attenuationDistance
const glm::dvec3 k_multiscatter{0.8, 0.5, 0.1};  // multiscatterColor
const double k_anisotropy = 0.3;

void add_volume_scatter(nlohmann::json& ext) {
    ext["KHR_materials_volume"] = {{"thicknessFactor", 1.0},
                                   {"attenuationColor", {k_color.x, k_color.y, k_color.z}},
                                   {"attenuationDistance", k_distance}};
    ext["KHR_materials_volume_scatter"] = {
        {"multiscatterColor", {k_multiscatter.x, k_multiscatter.y, k_multiscatter.z}},
        {"scatterAnisotropy", k_anisotropy}};
}

bool has_warning(const Scene& s, const std::string& part) {
    for (const std::string& w : s.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

/// Expects the file to be refused with one line that starts with its path and names `element` and `what`.
void expect_rejected(const std::string& path, const std::string& element, const std::string& what) {
    try {
        load_scene(path);
        ADD_FAILURE() << "accepted: " << element << " " << what;
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind(path, 0), 0u) << "message does not start with the file: " << m;
        EXPECT_NE(m.find(element), std::string::npos) << "does not name " << element << ": " << m;
        EXPECT_NE(m.find(what), std::string::npos) << m;
    }
}

}  // namespace

TEST(VolumeScatter, SingleScatterAlbedoIsTheDraftsConversion) {
    for (double m : {0.05, 0.1, 0.25, 0.5, 0.8, 0.9, 0.99})
        EXPECT_DOUBLE_EQ(single_scatter_albedo(m), draft_rho_ss(m)) << m;
    // Values worked out by hand from the README's constants (python, double precision).
    EXPECT_NEAR(single_scatter_albedo(0.5), 0.911708854747404, 1e-14);
    EXPECT_NEAR(single_scatter_albedo(0.1), 0.3842404538459805, 1e-14);
    // The ends: ρ_ms = 1 gives 1 up to the constants' rounding (2.7e-11), clamped; 0 is "no scattering" (the
    // rounded constants alone would give 5.7e-6).
    EXPECT_NEAR(single_scatter_albedo(1.0), 1.0, 1e-10);
    EXPECT_LE(single_scatter_albedo(1.0), 1.0);
    EXPECT_EQ(single_scatter_albedo(0.0), 0.0);
    EXPECT_NEAR(draft_rho_ss(0.0), 5.7e-6, 1e-7);
    // Monotone: a lighter multi-scatter colour always means a larger single-scatter albedo.
    for (double m = 0.0; m < 1.0; m += 0.01) EXPECT_LT(single_scatter_albedo(m), single_scatter_albedo(m + 0.01)) << m;
}

TEST(VolumeScatter, LoadsToTheSameMediumAsItsConvertedSnellMedium) {
    Scene scatter = load_scene(glass_box_with(add_volume_scatter));
    // The SNELL_medium the mapping of docs/scene_format.md gives, computed here from the file's numbers.
    glm::dvec3 sigma_s, sigma_a;
    for (int k = 0; k < 3; ++k) {
        double sigma_t = -std::log(k_color[k]) / k_distance, rho = draft_rho_ss(k_multiscatter[k]);
        sigma_s[k] = rho * sigma_t, sigma_a[k] = (1.0 - rho) * sigma_t;
    }
    Scene medium = load_scene(glass_box_with([&](nlohmann::json& ext) {
        ext["KHR_materials_volume"] = {{"thicknessFactor", 1.0}};
        ext["SNELL_medium"] = {{"sigmaS", {sigma_s.x, sigma_s.y, sigma_s.z}},
                               {"sigmaA", {sigma_a.x, sigma_a.y, sigma_a.z}},
                               {"g", k_anisotropy}};
    }));
    ASSERT_EQ(scatter.media.size(), 1u);
    ASSERT_EQ(medium.media.size(), 1u);
    const Medium &a = scatter.media[0], &b = medium.media[0];
    // Both sides compute the same expressions in double precision and JSON carries 17 digits: 1e-13 relative is a
    // few ulps, far below any difference a wrong mapping makes (the test's colours differ by > 10% per channel).
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(a.sigma_s[k], b.sigma_s[k], 1e-13 * b.sigma_t()[k]) << k;
        EXPECT_NEAR(a.sigma_a[k], b.sigma_a[k], 1e-13 * b.sigma_t()[k]) << k;
        EXPECT_NEAR(a.sigma_t()[k], -std::log(k_color[k]) / k_distance, 1e-13 * b.sigma_t()[k]) << k;
    }
    EXPECT_EQ(a.g, b.g);
    EXPECT_EQ(a.int_ior, b.int_ior);
    EXPECT_EQ(a.ext_ior, b.ext_ior);
    // Everything else the renderers read is the same too.
    EXPECT_EQ(scatter.triangles, medium.triangles);
    EXPECT_EQ(scatter.positions, medium.positions);
    EXPECT_EQ(scatter.materials.size(), medium.materials.size());
    EXPECT_EQ(scatter.lights.size(), medium.lights.size());
    // A scattering medium: no "absorption only" warning.
    EXPECT_FALSE(has_warning(scatter, "nothing will single-scatter"));
}

TEST(VolumeScatter, TheNewPropertyNameIsReadToo) {
    // PR #2453's head renamed multiscatterColor to multiscatterColorFactor: same meaning.
    Scene old_name = load_scene(glass_box_with(add_volume_scatter));
    Scene new_name = load_scene(glass_box_with([](nlohmann::json& ext) {
        add_volume_scatter(ext);
        nlohmann::json& s = ext["KHR_materials_volume_scatter"];
        s["multiscatterColorFactor"] = s["multiscatterColor"];
        s.erase("multiscatterColor");
    }));
    EXPECT_EQ(old_name.media[0].sigma_s, new_name.media[0].sigma_s);
    EXPECT_EQ(old_name.media[0].sigma_a, new_name.media[0].sigma_a);
}

TEST(VolumeScatter, SnellMediumWinsWithOneWarning) {
    Scene s = load_scene(glass_box_with([](nlohmann::json& ext) {
        add_volume_scatter(ext);
        ext["SNELL_medium"] = {{"sigmaS", {1, 2, 3}}, {"sigmaA", {0.5, 0.5, 0.5}}, {"g", -0.2}};
    }));
    ASSERT_EQ(s.media.size(), 1u);
    EXPECT_EQ(s.media[0].sigma_s, glm::dvec3(1, 2, 3));
    EXPECT_EQ(s.media[0].sigma_a, glm::dvec3(0.5));
    EXPECT_EQ(s.media[0].g, -0.2);
    int warnings = 0;
    for (const std::string& w : s.warnings)
        warnings +=
            w.find("SNELL_medium is used") != std::string::npos && w.find("materials[0] 'glass'") != std::string::npos;
    EXPECT_EQ(warnings, 1);
}

TEST(VolumeScatter, WithoutExtinctionOrColourNothingScatters) {
    // No attenuationDistance: σ_t = 0, whatever the multi-scatter colour; multiscatterColor 0 (the default): σ_s = 0.
    for (auto edit : {std::function<void(nlohmann::json&)>([](nlohmann::json& ext) {
                          add_volume_scatter(ext);
                          ext["KHR_materials_volume"].erase("attenuationDistance");
                      }),
                      std::function<void(nlohmann::json&)>([](nlohmann::json& ext) {
                          add_volume_scatter(ext);
                          ext["KHR_materials_volume_scatter"].erase("multiscatterColor");
                      })}) {
        Scene s = load_scene(glass_box_with(edit));
        ASSERT_EQ(s.media.size(), 1u);
        EXPECT_EQ(s.media[0].sigma_s, glm::dvec3(0.0));
        EXPECT_TRUE(has_warning(s, "nothing will single-scatter"));
    }
}

TEST(VolumeScatter, OnAnOpaqueMaterialItIsIgnoredWithAWarning) {
    Scene s = load_scene(glass_box_with([](nlohmann::json& ext) {
        add_volume_scatter(ext);
        ext.erase("KHR_materials_transmission");
    }));
    EXPECT_TRUE(s.media.empty());
    EXPECT_TRUE(has_warning(s, "KHR_materials_volume_scatter is ignored"));
}

TEST(VolumeScatter, MalformedValuesAreOneLineErrorsNamingFileAndElement) {
    const std::string element = "materials[0] 'glass' KHR_materials_volume_scatter";
    struct Case {
        const char* key;
        nlohmann::json value;
        const char* what;
    };
    const Case cases[] = {
        {"multiscatterColor", "white", "multiscatterColor must be an array of 3 numbers"},
        {"multiscatterColor", {0.5, 0.5}, "multiscatterColor must be an array of 3 numbers"},
        {"multiscatterColor", {0.5, "x", 0.5}, "multiscatterColor[1] is not a finite number"},
        {"multiscatterColor", {0.5, 1.5, 0.5}, "multiscatterColor must lie in [0, 1]"},
        {"multiscatterColor", {-0.1, 0.5, 0.5}, "multiscatterColor must lie in [0, 1]"},
        {"multiscatterColorFactor", {0.5, 0.5, 0.5}, "has both multiscatterColor and multiscatterColorFactor"},
        {"scatterAnisotropy", "forward", "scatterAnisotropy is not a number"},
        {"scatterAnisotropy", 1.0, "scatterAnisotropy must lie in (-1, 1)"},
        {"scatterAnisotropy", -1.0, "scatterAnisotropy must lie in (-1, 1)"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(std::string(c.key) + " = " + c.value.dump());
        expect_rejected(glass_box_with([&](nlohmann::json& ext) {
                            add_volume_scatter(ext);
                            ext["KHR_materials_volume_scatter"][c.key] = c.value;
                        }),
                        element, c.what);
    }
    // The extension itself not an object: the document-wide check names it by its JSON path.
    expect_rejected(glass_box_with([](nlohmann::json& ext) { ext["KHR_materials_volume_scatter"] = 0.5; }),
                    "materials[0].extensions.KHR_materials_volume_scatter", "is not an object");
}

}  // namespace snell
