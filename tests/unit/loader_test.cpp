// The glTF loader on generated scenes: every rule of scene-format.md, accepted and rejected cases.
#include "core/error.h"
#include "scene/gltf_loader.h"
#include "solver/scene_analysis.h"
#include "scene/scene_edit.h"
#include "tests/support/gltf_writer.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace snell {

using test::TestScene;

namespace {

Scene load(const TestScene& s) {
    std::string dir = test::make_temp_dir("loader");
    return load_scene(test::write_gltf(s, dir));
}

/// Expects loading to fail with a one-line message containing every `parts` substring and the file name.
void expect_rejected(const TestScene& s, std::initializer_list<const char*> parts) {
    std::string dir = test::make_temp_dir("reject");
    std::string path = test::write_gltf(s, dir);
    try {
        load_scene(path);
        ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind(path, 0), 0u) << "message does not start with the file: " << m;
        for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << "missing '" << p << "' in: " << m;
    }
}

}  // namespace

TEST(Loader, GlassBoxLoadsInWorldSpace) {
    Scene s = load(test::glass_box_scene());
    ASSERT_EQ(s.boundaries.size(), 1u);
    EXPECT_EQ(s.triangle_count(), 12u);
    EXPECT_EQ(s.media.size(), 1u);
    EXPECT_DOUBLE_EQ(s.media[0].eta(), 1.5);
    EXPECT_DOUBLE_EQ(s.media[0].sigma_s.x, 1.0);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_DOUBLE_EQ(s.lights[0].position.z, 4.0);
    EXPECT_TRUE(s.camera_from_file);
    EXPECT_DOUBLE_EQ(s.camera.position.z, 6.0);
    EXPECT_NEAR(s.camera.forward.z, -1.0, 1e-12);
    EXPECT_EQ(s.triangle_medium[0], 0u);
    SceneAnalysis a = analyze_scene(s);
    EXPECT_TRUE(a.flat_boundaries);
    EXPECT_FALSE(a.shading_normals);
    EXPECT_TRUE(a.boundaries[0].convex);
    EXPECT_FALSE(a.needs_inner_visibility);
}

TEST(Loader, TransformsApplyTranslationRotationAndScale) {
    TestScene sc = test::glass_box_scene();
    sc.nodes[0].translation = {10, 0, 0};
    sc.nodes[0].scale = {2, 1, 1};
    sc.nodes[0].rotation = {0, 0, std::sin(0.25 * 3.14159265358979), std::cos(0.25 * 3.14159265358979)};  // 90° about z
    sc.nodes[1].translation = {10, 0, 5};
    Scene s = load(sc);
    Bounds3 b = triangle_bounds(s, 0, 12);
    // Scale 2 along x, then rotated by 90° about z: extent 2 along x, 4 along y, centred at x = 10.
    EXPECT_NEAR(b.lo.x, 9.0, 1e-6);
    EXPECT_NEAR(b.hi.x, 11.0, 1e-6);
    EXPECT_NEAR(b.lo.y, -2.0, 1e-6);
    EXPECT_NEAR(b.hi.y, 2.0, 1e-6);
}

TEST(Loader, MirroredBoundaryIsRewoundAndStaysOutward) {
    // A negative scale mirrors the node: glTF says the winding flips with the determinant's sign, so the
    // loader re-winds and the boundary still passes the outward-orientation check.
    TestScene sc = test::glass_box_scene();
    sc.nodes[0].scale = {-1, 1, 1};
    Scene s = load(sc);
    ASSERT_EQ(s.boundaries.size(), 1u);
    for (uint32_t t = 0; t < 12; ++t) {
        glm::dvec3 n = triangle_geometric_normal(s, t);
        glm::dvec3 c = (glm::dvec3(s.positions[s.triangles[t].x]) + glm::dvec3(s.positions[s.triangles[t].y]) +
                        glm::dvec3(s.positions[s.triangles[t].z])) /
                       3.0;
        EXPECT_GT(glm::dot(n, c), 0.0) << "triangle " << t << " faces inward after mirroring";
    }
}

TEST(Loader, InsideOutBoundaryIsRejected) {
    TestScene sc = test::glass_box_scene();
    sc.meshes[0] = test::reversed(sc.meshes[0]);
    expect_rejected(sc, {"inside-out", "nodes[0] 'box'"});
}

TEST(Loader, MirroredInsideOutBoundaryIsRejected) {
    // Reversed winding AND a mirror: the two flips do not cancel in the file's intent (glTF defines winding
    // after the transform), so the result is inside-out.
    TestScene sc = test::glass_box_scene();
    sc.meshes[0] = test::reversed(sc.meshes[0]);
    sc.nodes[0].scale = {1, -1, 1};
    expect_rejected(sc, {"inside-out"});
}

TEST(Loader, OpenBoundaryIsRejected) {
    TestScene sc = test::glass_box_scene();
    sc.meshes[0] = test::open_box_mesh({-1, -1, -1}, {1, 1, 1});
    expect_rejected(sc, {"open", "edges"});
}

TEST(Loader, MisorientedBoundaryIsRejected) {
    TestScene sc = test::glass_box_scene();
    std::swap(sc.meshes[0].indices[1], sc.meshes[0].indices[2]);
    expect_rejected(sc, {"not consistently oriented"});
}

TEST(Loader, LightInsideMediumIsRejected) {
    TestScene sc = test::glass_box_scene();
    sc.nodes[1].translation = {0.1, 0.2, 0.3};
    expect_rejected(sc, {"light", "inside the medium boundary"});
}

TEST(Loader, SphereLightTouchingBoundaryIsRejected) {
    TestScene sc = test::glass_box_scene();
    sc.lights[0].radius = 3.5;  // centre 4 above the top face at z = 1 → 3 away
    expect_rejected(sc, {"intersects the medium boundary"});
}

TEST(Loader, DirectionalLightShinesAlongTheNodesMinusZ) {
    TestScene sc = test::glass_box_scene();
    sc.lights[0].type = "directional";
    sc.lights[0].intensity = 3.0;
    // 90° about +X turns the node's −Z into +Y; the node sits inside the box, which a light at infinity may.
    sc.nodes[1].rotation = {std::sqrt(0.5), 0, 0, std::sqrt(0.5)};
    sc.nodes[1].translation = {0.1, 0.2, 0.3};
    sc.nodes[1].scale = {2, 5, 0.5};  // scale does not turn a direction
    Scene s = load(sc);
    ASSERT_EQ(s.lights.size(), 1u);
    const Light& l = s.lights[0];
    EXPECT_EQ(l.type, LightType::directional);
    EXPECT_TRUE(l.at_infinity());
    EXPECT_NEAR(l.direction.x, 0.0, 1e-12);
    EXPECT_NEAR(l.direction.y, 1.0, 1e-12);
    EXPECT_NEAR(l.direction.z, 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(l.intensity.x, 3.0);  // lux, read as W/m² (scene-format.md)
    EXPECT_EQ(light_kind(l), "directional");
    SceneAnalysis a = analyze_scene(s);
    EXPECT_TRUE(a.directional_lights);
    // It has no position to move (`render --light`, the viewer script's `light`): refused, saying why.
    EXPECT_FALSE(light_position_valid(s, 0, {0, 0, 5}));
    try {
        set_light_position(s, 0, {0, 0, 5});
        ADD_FAILURE() << "a directional light was given a position";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("is directional"), std::string::npos) << e.what();
    }
}

TEST(Loader, SpotLightKeepsItsConeAndFallsOffAsTheSpecificationSays) {
    TestScene sc = test::glass_box_scene();
    sc.lights[0].type = "spot";
    sc.lights[0].spot = {0.2, 0.5};
    Scene s = load(sc);
    ASSERT_EQ(s.lights.size(), 1u);
    const Light& l = s.lights[0];
    EXPECT_EQ(l.type, LightType::spot);
    EXPECT_DOUBLE_EQ(l.inner_cone, 0.2);
    EXPECT_DOUBLE_EQ(l.outer_cone, 0.5);
    EXPECT_DOUBLE_EQ(l.position.z, 4.0);
    EXPECT_NEAR(l.direction.z, -1.0, 1e-12);
    // The specification's falloff: 1 inside the inner cone, 0 outside the outer, (cos θ·scale + offset)² between.
    auto at = [&](double theta) { return spot_falloff(l, glm::dvec3(std::sin(theta), 0, -std::cos(theta))); };
    EXPECT_DOUBLE_EQ(at(0.0), 1.0);
    EXPECT_DOUBLE_EQ(at(0.19), 1.0);
    EXPECT_DOUBLE_EQ(at(0.51), 0.0);
    const double mid = (std::cos(0.35) - std::cos(0.5)) / (std::cos(0.2) - std::cos(0.5));
    EXPECT_NEAR(at(0.35), mid * mid, 1e-12);
    // An empty spot object: the defaults 0 and π/4.
    sc.lights[0].spot.clear();
    Scene d = load(sc);
    EXPECT_DOUBLE_EQ(d.lights[0].inner_cone, 0.0);
    EXPECT_NEAR(d.lights[0].outer_cone, 0.25 * 3.14159265358979, 1e-9);
}

TEST(Loader, BadLightsAreRejectedNamingTheLight) {
    auto with = [](const char* type, std::vector<double> spot = {}, double radius = 0.0) {
        TestScene sc = test::glass_box_scene();
        sc.lights[0].type = type;
        sc.lights[0].spot = std::move(spot);
        sc.lights[0].radius = radius;
        return sc;
    };
    expect_rejected(with("spot", {0.5, 0.2}), {"lights[0]", "innerConeAngle"});  // inner >= outer
    expect_rejected(with("spot", {0.3, 0.3}), {"lights[0]", "innerConeAngle"});
    expect_rejected(with("spot", {-0.1, 0.3}), {"lights[0]", "innerConeAngle"});
    expect_rejected(with("spot", {0.1, 1.6}), {"lights[0]", "outerConeAngle"});  // past π/2
    expect_rejected(with("spot", {0.0, 0.0}), {"lights[0]", "outerConeAngle"});
    expect_rejected(with("area"), {"lights[0]", "type 'area'"});
    expect_rejected(with("spot", {}, 0.1), {"lights[0]", "SNELL_light_sphere", "point lights only"});
    expect_rejected(with("directional", {}, 0.1), {"lights[0]", "SNELL_light_sphere", "point lights only"});
    // A directional light's node with zero scale has no direction (refused as a singular transform).
    TestScene flat = with("directional");
    flat.nodes[1].scale = {1, 1, 0};
    expect_rejected(flat, {"nodes[1]", "singular"});
}

TEST(Loader, CameraInsideMediumIsRejected) {
    TestScene sc = test::glass_box_scene();
    sc.nodes[2].translation = {0, 0, 0.5};
    expect_rejected(sc, {"camera", "inside the medium boundary"});
}

TEST(Loader, NestedMediaAreRejected) {
    TestScene sc = test::glass_box_scene();
    sc.meshes.push_back(test::box_mesh({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}));
    test::TestNode inner;
    inner.name = "inner";
    inner.mesh = 1;
    inner.material = 0;
    sc.nodes.push_back(inner);
    expect_rejected(sc, {"nested media"});
}

TEST(Loader, BoundaryIorBelowOneIsRejected) {
    TestScene sc = test::glass_box_scene();
    sc.materials[0].ior = 0.5;
    expect_rejected(sc, {"materials[0] 'glass'", "ior"});
}

TEST(Loader, InvalidMediumCoefficientsAreRejected) {
    TestScene sc = test::glass_box_scene();
    sc.materials[0].g = 1.0;
    expect_rejected(sc, {"SNELL_medium", "g must lie in (-1, 1)"});
    sc = test::glass_box_scene();
    sc.materials[0].sigma_s = {-1, 0, 0};
    expect_rejected(sc, {"sigmaS"});
}

TEST(Loader, OpaqueObjectInsideMediumIsAnOccluder) {
    TestScene sc = test::glass_box_scene();
    sc.meshes.push_back(test::box_mesh({-0.3f, -0.3f, -0.3f}, {0.3f, 0.3f, 0.3f}));
    test::TestMaterial grey;
    grey.name = "grey";
    sc.materials.push_back(grey);
    test::TestNode inner;
    inner.name = "inclusion";
    inner.mesh = 1;
    inner.material = 1;
    sc.nodes.push_back(inner);
    Scene s = load(sc);
    SceneAnalysis a = analyze_scene(s);
    EXPECT_EQ(a.opaque_inside, 12u);
    EXPECT_EQ(a.opaque_outside, 0u);
    EXPECT_TRUE(a.occluders_in_media);
    EXPECT_TRUE(a.needs_inner_visibility);
    EXPECT_EQ(a.boundaries[0].occluder_triangles, 12u);
}

TEST(Loader, SmoothNormalsMakeShadingTriangles) {
    TestScene sc = test::glass_box_scene();
    // Normals pointing radially out of the box centre: not equal to the facet normals.
    for (const auto& p : sc.meshes[0].positions) {
        float l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        sc.meshes[0].normals.push_back({p[0] / l, p[1] / l, p[2] / l});
    }
    Scene s = load(sc);
    SceneAnalysis a = analyze_scene(s);
    EXPECT_TRUE(a.shading_normals);
    EXPECT_EQ(a.boundaries[0].shading_triangles, 12u);
}

TEST(Loader, DegenerateTrianglesAreDroppedWithAWarning) {
    TestScene sc = test::glass_box_scene();
    test::TestMesh floor;
    floor.positions = {{-3, -3, -2}, {3, -3, -2}, {3, 3, -2}, {0, 0, -2}};
    floor.indices = {0, 1, 2, 0, 3, 2};  // the second triangle is collinear... (0,3,2) lie on the diagonal
    sc.meshes.push_back(floor);
    test::TestMaterial grey;
    grey.name = "grey";
    sc.materials.push_back(grey);
    test::TestNode n;
    n.name = "floor";
    n.mesh = 1;
    n.material = 1;
    sc.nodes.push_back(n);
    Scene s = load(sc);
    EXPECT_EQ(s.triangle_count(), 13u);
    bool warned = false;
    for (const auto& w : s.warnings) warned |= w.find("degenerate") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(Loader, SceneWithoutCameraIsFramed) {
    TestScene sc = test::glass_box_scene();
    sc.nodes[2].camera = false;
    Scene s = load(sc);
    EXPECT_FALSE(s.camera_from_file);
    EXPECT_GT(s.camera.position.z, 1.0);
}

namespace {

/// The glass box with a sphere light (so every extension snell reads is present), edited as JSON by `edit`,
/// written to a fresh folder; returns the path.
std::string edited_glass_box(const std::function<void(nlohmann::json&)>& edit) {
    TestScene sc = test::glass_box_scene();
    for (test::TestLight& l : sc.lights) l.radius = 0.01;
    nlohmann::json doc = nlohmann::json::parse(test::to_gltf_json(sc));
    edit(doc);
    std::string path = test::make_temp_dir("loader-ext") + "/scene.gltf";
    std::ofstream(path) << doc.dump();
    return path;
}

/// Expects the edited scene to be refused with one line naming the file, `element` and "not an object".
void expect_not_an_object(const std::function<void(nlohmann::json&)>& edit, const std::string& element) {
    std::string path = edited_glass_box(edit);
    try {
        load_scene(path);
        ADD_FAILURE() << element << ": accepted";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind(path, 0), 0u) << "message does not start with the file: " << m;
        EXPECT_NE(m.find(element + ": "), std::string::npos) << "does not name " << element << ": " << m;
        EXPECT_NE(m.find("not an object"), std::string::npos) << m;
    }
}

/// The index of the first node carrying a KHR_lights_punctual link.
size_t light_node(const nlohmann::json& doc) {
    for (size_t i = 0; i < doc["nodes"].size(); ++i) {
        const nlohmann::json& n = doc["nodes"][i];
        if (n.contains("extensions") && n["extensions"].contains("KHR_lights_punctual")) return i;
    }
    throw Error("the glass box has no light node");
}

}  // namespace

TEST(Loader, EditedGlassBoxLoadsWithEveryExtension) {
    // The control of the tests below: unedited, the scene loads with its medium and its sphere light.
    Scene s = load_scene(edited_glass_box([](nlohmann::json&) {}));
    ASSERT_EQ(s.media.size(), 1u);
    EXPECT_GT(s.media[0].sigma_s.x, 0.0);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_DOUBLE_EQ(s.lights[0].radius, 0.01);
}

TEST(Loader, KnownExtensionThatIsNotAnObjectIsAnError) {
    // tinygltf 2.7 drops an extension whose value is not an object, so the medium, the index or the light
    // silently became "absent" (σ_s = 0, η = 1.5, no light). Every known extension, in every place it goes,
    // with every non-object JSON type.
    const nlohmann::json bad_values[] = {3, "SNELL_medium", nlohmann::json::array({1, 2}), true, nullptr};
    const size_t n = light_node(nlohmann::json::parse(test::to_gltf_json(test::glass_box_scene())));
    for (const nlohmann::json& bad : bad_values) {
        SCOPED_TRACE(bad.dump());
        for (const char* ext : {"SNELL_medium", "KHR_materials_volume", "KHR_materials_ior",
                                "KHR_materials_transmission", "KHR_materials_volume_scatter"})
            expect_not_an_object([&](nlohmann::json& d) { d["materials"][0]["extensions"][ext] = bad; },
                                 std::string("materials[0].extensions.") + ext);
        expect_not_an_object([&](nlohmann::json& d) { d["nodes"][n]["extensions"]["KHR_lights_punctual"] = bad; },
                             "nodes[" + std::to_string(n) + "].extensions.KHR_lights_punctual");
        expect_not_an_object([&](nlohmann::json& d) { d["extensions"]["KHR_lights_punctual"] = bad; },
                             "extensions.KHR_lights_punctual");
        expect_not_an_object(
            [&](nlohmann::json& d) {
                d["extensions"]["KHR_lights_punctual"]["lights"][0]["extensions"]["SNELL_light_sphere"] = bad;
            },
            "extensions.KHR_lights_punctual.lights[0].extensions.SNELL_light_sphere");
    }
}

TEST(Loader, ExtensionsThatAreNotAnObjectAreAnError) {
    // An `extensions` member that is not an object hides every extension in it the same way.
    expect_not_an_object([](nlohmann::json& d) { d["materials"][0]["extensions"] = nlohmann::json::array(); },
                         "materials[0].extensions");
    expect_not_an_object([](nlohmann::json& d) { d["extensions"] = 1; }, "extensions");
}

TEST(Loader, DeeplyNestedJsonIsWalkedWithoutRecursion) {
    // The extension check visits every object and array: 100 000 nested arrays under an unknown key must
    // cost neither the stack (an explicit one) nor a path string per level (spelled out only for errors).
    std::string json = test::to_gltf_json(test::glass_box_scene());
    const size_t depth = 100000;
    json.insert(1, "\"deep\":" + std::string(depth, '[') + std::string(depth, ']') + ",");
    const auto* bytes = reinterpret_cast<const uint8_t*>(json.data());
    Scene s = load_scene_from_memory(bytes, json.size(), "deep.gltf", false);
    EXPECT_EQ(s.media.size(), 1u);
}

TEST(Loader, UnknownExtensionsAndExtrasAreNotChecked) {
    // snell reads neither, so their content is not its to judge: the scene loads as before.
    Scene s = load_scene(edited_glass_box([](nlohmann::json& d) {
        d["materials"][0]["extensions"]["VENDOR_something"] = 7;
        d["materials"][0]["extras"] = {{"extensions", 5}, {"SNELL_medium", 1}};
    }));
    ASSERT_EQ(s.media.size(), 1u);
    EXPECT_GT(s.media[0].sigma_s.x, 0.0);
}

}  // namespace snell
