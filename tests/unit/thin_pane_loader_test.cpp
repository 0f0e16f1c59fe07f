// The loader on thin-walled glass: KHR_materials_transmission without a KHR_materials_volume thickness is a thin pane
// (transmission and ior kept, counted apart from opaque triangles, no "opaque" warning), not an opaque surface; a
// pane inside a medium and a pane of ior 0 are refused naming the material; Blender's transmission test file loads
// its transmissive spheres as panes.
#include "core/error.h"
#include "scene/gltf_loader.h"
#include "solver/scene_analysis.h"
#include "tests/support/gltf_writer.h"
#include "tests/support/pane_scenes.h"

#include <fstream>
#include <gtest/gtest.h>

namespace snell {

namespace {

const Material* find_material(const Scene& s, const std::string& name) {
    for (const Material& m : s.materials)
        if (m.name == name) return &m;
    return nullptr;
}

/// Loading fails with one line that starts with the file and holds every part.
void expect_rejected(const test::TestScene& s, std::initializer_list<const char*> parts) {
    const std::string path = test::write_gltf(s, test::make_temp_dir("pane-reject"));
    try {
        load_scene(path);
        ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind(path, 0), 0u) << m;
        for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << "missing '" << p << "' in: " << m;
    }
}

}  // namespace

TEST(ThinPaneLoader, TransmissionWithoutAVolumeIsAPaneNotAnOpaqueSurface) {
    const Scene s = test::front_scene(true);
    const Material* pane = find_material(s, "pane");
    ASSERT_NE(pane, nullptr);
    EXPECT_EQ(pane->kind, SurfaceKind::pane);  // the old loader: SurfaceKind::opaque
    EXPECT_DOUBLE_EQ(pane->transmission, test::k_pane_transmission);
    EXPECT_DOUBLE_EQ(pane->ior, test::k_pane_ior);
    for (const std::string& w : s.warnings) EXPECT_EQ(w.find("opaque"), std::string::npos) << w;
    const SceneAnalysis a = analyze_scene(s);
    EXPECT_EQ(a.pane_triangles, 2u);
    EXPECT_EQ(a.opaque_outside, 0u);
    EXPECT_EQ(s.boundaries.size(), 1u);  // the box stays the only medium
    bool said = false;
    for (const std::string& m : a.machinery()) said = said || m.find("thin panes") != std::string::npos;
    EXPECT_TRUE(said);
    // Without KHR_materials_ior the glass has glTF's default index 1.5.
    test::TestScene t;
    t.materials.push_back(test::pane_material(0.5));
    t.meshes.push_back(test::quad_mesh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1, 1));
    t.nodes.push_back(test::TestNode{"quad", 0, 0, {}, {}, {}, -1, false});
    std::string json = test::to_gltf_json(t);
    const std::string ior = "\"KHR_materials_ior\":{\"ior\":2.5},";
    ASSERT_NE(json.find(ior), std::string::npos);
    json.erase(json.find(ior), ior.size());
    const std::string dir = test::make_temp_dir("pane-default-ior");
    std::ofstream(dir + "/scene.gltf") << json;
    const Scene d = load_scene(dir + "/scene.gltf");
    ASSERT_EQ(d.materials.size(), 1u);
    EXPECT_EQ(d.materials[0].kind, SurfaceKind::pane);
    EXPECT_DOUBLE_EQ(d.materials[0].ior, 1.5);
}

TEST(ThinPaneLoader, PaneInsideAMediumIsRefusedNamingIt) {
    test::TestScene s = test::glass_box_scene();  // a glass box [−1, 1]³
    s.materials.push_back(test::pane_material());
    s.meshes.push_back(test::quad_mesh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.5f, 0.5f));
    s.nodes.push_back(
        test::TestNode{"inner pane", int(s.meshes.size()) - 1, int(s.materials.size()) - 1, {}, {}, {}, -1, false});
    expect_rejected(s, {"material 'pane'", "thin pane", "inside the medium boundary"});
}

TEST(ThinPaneLoader, PaneOfIorZeroIsRefused) {
    test::TestScene s;
    s.materials.push_back(test::pane_material(0.5, 0.0));
    s.meshes.push_back(test::quad_mesh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1, 1));
    s.nodes.push_back(test::TestNode{"quad", 0, 0, {}, {}, {}, -1, false});
    expect_rejected(s, {"materials[0]", "ior 0", "thin pane"});
}

TEST(ThinPaneLoader, BlendersTransmissionTestLoadsItsSpheresAsPanes) {
    // Five closed UV spheres: "pbr" without transmission, then transmissionFactor 0.8, a texture with factor 1 and
    // 0.7, and a texture without a factor (the default factor 0: opaque). The textures are not read (warned).
    const Scene s =
        load_scene(std::string(SNELL_SHARED_DIR) + "/assets-external/BlenderIO-TransmissionTest/15_transmission.gltf");
    const std::pair<const char*, double> expected[] = {
        {"transmissionFactor", 0.8}, {"transmissionTexture", 1.0}, {"transmissionFactorTexture", 0.7}};
    for (const auto& [name, t] : expected) {
        const Material* m = find_material(s, name);
        ASSERT_NE(m, nullptr) << name;
        EXPECT_EQ(m->kind, SurfaceKind::pane) << name;
        EXPECT_DOUBLE_EQ(m->transmission, t) << name;
        EXPECT_DOUBLE_EQ(m->ior, 1.5) << name;
    }
    EXPECT_EQ(find_material(s, "pbr")->kind, SurfaceKind::opaque);
    EXPECT_EQ(find_material(s, "transmissionTextureNoFactor")->kind, SurfaceKind::opaque);
    bool texture_warned = false;
    for (const std::string& w : s.warnings) {
        EXPECT_EQ(w.find("rendered as an opaque surface"), std::string::npos) << w;
        texture_warned = texture_warned || w.find("transmissionTexture is not read") != std::string::npos;
    }
    EXPECT_TRUE(texture_warned);
    EXPECT_EQ(analyze_scene(s).pane_triangles, 3u * 960u);
}

}  // namespace snell
