// Every committed asset loads and matches its documented summary (assets/README.md), and the committed files are
// exactly what the committed generator writes.
#include "scene/gltf_loader.h"
#include "solver/scene_analysis.h"
#include "tests/support/gltf_writer.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>

namespace snell {

namespace {

struct Expected {
    uint32_t boundary, opaque_inside, opaque_outside;
    bool shading;  ///< some boundary triangle has shading normals
    bool sphere;   ///< the light has a radius
    double eta;    ///< of the first medium
};

const std::map<std::string, Expected>& expectations() {
    static const std::map<std::string, Expected> t = {
        {"teapot", {12, 4096, 0, false, false, 1.5}},
        {"teapot_sphere_light", {12, 4096, 0, false, true, 1.5}},
        {"cuboctahedron", {20, 0, 0, false, false, 1.5}},
        {"cuboctahedron_sphere_light", {20, 0, 0, false, true, 1.5}},
        {"amber", {36, 11352, 0, false, false, 1.54}},
        {"glass_tile", {804, 0, 60, true, false, 1.5}},
        {"glass_tile_sphere_light", {804, 0, 60, true, true, 1.5}},
        {"glass_mosaic", {20224, 0, 1450, true, false, 1.5}},
        {"pool", {2788, 4324, 0, true, false, 1.33}},
        {"pool_sphere_light", {2788, 4324, 0, true, true, 1.33}},
        {"pool_sun", {2788, 4324, 0, true, false, 1.33}},
        {"bumpy_sphere", {9680, 0, 0, true, false, 1.5}},
        {"bumpy_sphere_sphere_light", {9680, 0, 0, true, true, 1.5}},
        {"index_matched_box", {12, 0, 0, false, false, 1.0}},
        {"index_matched_box_sphere_light", {12, 0, 0, false, true, 1.0}},
        {"flat_slab", {12, 0, 0, false, false, 1.5}},
        {"flat_slab_sphere_light", {12, 0, 0, false, true, 1.5}},
        {"sphere_80", {80, 0, 0, true, false, 1.5}},
        {"sphere_1280", {1280, 0, 0, true, false, 1.5}},
        {"sphere_1280_sphere_light", {1280, 0, 0, true, true, 1.5}},
        {"sphere_20480", {20480, 0, 0, true, false, 1.5}},
    };
    return t;
}

const std::string k_assets = std::string(SNELL_SOURCE_DIR) + "/assets";

}  // namespace

TEST(Assets, EveryCommittedSceneMatchesItsSummary) {
    size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(k_assets)) {
        if (e.path().extension() != ".glb") continue;
        ++files;
        std::string name = e.path().stem().string();
        auto it = expectations().find(name);
        ASSERT_NE(it, expectations().end()) << "asset without an expectation: " << name;
        const Expected& x = it->second;
        Scene s = load_scene(e.path().string());
        SceneAnalysis a = analyze_scene(s);
        EXPECT_EQ(a.boundary_triangles, x.boundary) << name;
        EXPECT_EQ(a.opaque_inside, x.opaque_inside) << name;
        EXPECT_EQ(a.opaque_outside, x.opaque_outside) << name;
        EXPECT_EQ(a.shading_normals, x.shading) << name;
        ASSERT_EQ(s.lights.size(), 1u) << name;
        EXPECT_EQ(s.lights[0].radius > 0, x.sphere) << name;
        // The sun analogues (`*_sun`) carry a directional light, every other asset a point light.
        const bool sun = name.size() > 4 && name.compare(name.size() - 4, 4, "_sun") == 0;
        EXPECT_EQ(s.lights[0].type, sun ? LightType::directional : LightType::point) << name;
        EXPECT_TRUE(s.camera_from_file) << name;
        ASSERT_FALSE(s.media.empty()) << name;
        EXPECT_NEAR(s.media[0].eta(), x.eta, 1e-9) << name;
        EXPECT_TRUE(s.warnings.empty()) << name << ": " << (s.warnings.empty() ? "" : s.warnings[0]);
    }
    EXPECT_EQ(files, expectations().size());
}

TEST(Assets, GeneratorReproducesTheCommittedFilesByteForByte) {
    std::string out = test::make_temp_dir("assets");
    std::string cmd = "python3 \"" + k_assets + "/generate.py\" --out \"" + out + "\" > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    for (const auto& [name, x] : expectations()) {
        (void)x;
        auto read = [](const std::string& p) {
            std::ifstream f(p, std::ios::binary);
            return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        };
        std::string committed = read(k_assets + "/" + name + ".glb"), fresh = read(out + "/" + name + ".glb");
        EXPECT_FALSE(committed.empty()) << name;
        EXPECT_EQ(committed, fresh) << name
                                    << ".glb differs from what assets/generate.py writes: regenerate and commit";
    }
}

}  // namespace snell
