// Every file of glTF-Validator's test suite and tinygltf's BoundsChecking/regression models is either loaded or
// rejected with a clean one-line error, as a table derived from each file's .report.json says.
//
// Expectation: a file the validator reports with numErrors == 0 must load, one with errors must be rejected,
// except for the deviations listed below, each with its reason. A deviation whose file disappears fails the test,
// so the table cannot rot silently.
#include "core/error.h"
#include "scene/gltf_loader.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <unistd.h>

namespace snell {

namespace fs = std::filesystem;

namespace {

enum class Outcome { load, reject };

struct Deviation {
    Outcome outcome;
    const char* why;
};

const std::string k_root = std::string(SNELL_SHARED_DIR) + "/assets-external/";

/// Files whose outcome in snell differs from the validator's verdict, keyed by path under assets-external/.
const std::map<std::string, Deviation>& deviations() {
    static const std::map<std::string, Deviation> table = {
        // --- valid per the validator, refused by snell ---
        {"glTF-Validator-tests/base/data/accessor/unknown_type.gltf",
         {Outcome::reject, "tinygltf 2.7 refuses an unknown accessor type even when unused"}},
        {"glTF-Validator-tests/base/data/accessor/valid.gltf",
         {Outcome::reject, "a .gltf buffer without uri has no data (tinygltf 2.7)"}},
        {"glTF-Validator-tests/base/data/buffer/custom_property.gltf",
         {Outcome::reject, "buffer without uri in a .gltf"}},
        {"glTF-Validator-tests/base/data/buffer/data_uri.glb",
         {Outcome::reject, "non-base64 data: URI (tinygltf 2.7 decodes base64 only)"}},
        {"glTF-Validator-tests/base/data/buffer/non_relative_uri.gltf",
         {Outcome::reject, "snell policy: only relative URIs inside the scene folder (no http:)"}},
        {"glTF-Validator-tests/base/data/buffer/valid_placeholder.glb",
         {Outcome::reject, "placeholder buffer larger than the BIN chunk (tinygltf 2.7)"}},
        {"glTF-Validator-tests/base/data/json/integer_written_as_float.gltf",
         {Outcome::reject, "buffer without uri in a .gltf"}},
        {"glTF-Validator-tests/base/data/mesh/valid.gltf",
         {Outcome::reject, "accessors without bufferView used by a primitive (tinygltf 2.7)"}},
        {"glTF-Validator-tests/base/data/node/valid.gltf",
         {Outcome::reject, "skin without inverseBindMatrices (tinygltf 2.7)"}},
        {"glTF-Validator-tests/base/data/root/named_objects.gltf", {Outcome::reject, "buffer without uri in a .gltf"}},
        {"glTF-Validator-tests/base/data/root/unused_objects.gltf", {Outcome::reject, "buffer without uri in a .gltf"}},
        // --- invalid per the validator, loaded by snell: the error changes nothing snell renders ---
        {"glTF-Validator-tests/base/data/accessor/byteoffset_no_bufferview.gltf",
         {Outcome::load, "byteOffset 0 without bufferView: zeros, harmless"}},
        {"glTF-Validator-tests/base/data/accessor/empty_array.gltf", {Outcome::load, "empty top-level array"}},
        {"glTF-Validator-tests/base/data/buffer/empty_array.gltf", {Outcome::load, "empty top-level array"}},
        {"glTF-Validator-tests/base/data/buffer_view/empty_array.gltf", {Outcome::load, "empty top-level array"}},
        {"glTF-Validator-tests/base/data/material/empty_array.gltf", {Outcome::load, "empty top-level array"}},
        {"glTF-Validator-tests/base/data/mesh/empty_array.gltf", {Outcome::load, "empty top-level array"}},
        {"glTF-Validator-tests/base/data/node/empty_array.gltf", {Outcome::load, "empty top-level array"}},
        {"glTF-Validator-tests/base/data/node/empty_children_array.gltf", {Outcome::load, "empty children array"}},
        {"glTF-Validator-tests/base/data/scene/empty_array.gltf", {Outcome::load, "empty top-level array"}},
        {"glTF-Validator-tests/base/data/scene/empty_nodes_array.gltf", {Outcome::load, "empty scene"}},
        {"glTF-Validator-tests/ext/KHR_lights_punctual/data/light/empty_lights_array.gltf",
         {Outcome::load, "empty lights array"}},
        {"glTF-Validator-tests/ext/KHR_lights_punctual/data/light/empty_object.gltf",
         {Outcome::load, "empty extension object"}},
        {"glTF-Validator-tests/base/data/accessor_data/out_of_range_elements_float.gltf",
         {Outcome::load, "min/max metadata mismatch: snell computes its own bounds"}},
        {"glTF-Validator-tests/base/data/accessor_data/out_of_range_elements_sint16.gltf",
         {Outcome::load, "min/max metadata mismatch"}},
        {"glTF-Validator-tests/base/data/accessor_data/out_of_range_elements_sint8.gltf",
         {Outcome::load, "min/max metadata mismatch"}},
        {"glTF-Validator-tests/base/data/accessor_data/out_of_range_elements_uint16.gltf",
         {Outcome::load, "min/max metadata mismatch"}},
        {"glTF-Validator-tests/base/data/accessor_data/out_of_range_elements_uint32.gltf",
         {Outcome::load, "min/max metadata mismatch"}},
        {"glTF-Validator-tests/base/data/accessor_data/out_of_range_elements_uint8.gltf",
         {Outcome::load, "min/max metadata mismatch"}},
        {"glTF-Validator-tests/base/data/buffer_view/invalid_stride_too_big.gltf",
         {Outcome::load, "stride larger than an unused view: every accessor is range-checked"}},
        {"glTF-Validator-tests/base/data/buffer_view/invalid_stride_wrong_target.gltf",
         {Outcome::load, "stride on an unused index view; index accessors with a stride are refused"}},
        {"glTF-Validator-tests/base/data/glb/bom.glb",
         {Outcome::load, "a UTF-8 byte-order mark before the JSON is skipped"}},
        {"glTF-Validator-tests/base/data/json/bom.gltf",
         {Outcome::load, "a UTF-8 byte-order mark before the JSON is skipped"}},
        {"glTF-Validator-tests/base/data/mesh/accessor_attribute_uint32.gltf",
         {Outcome::load, "an attribute snell does not read"}},
        {"glTF-Validator-tests/base/data/mesh/invalid_attribute.gltf",
         {Outcome::load, "an attribute snell does not read"}},
        {"glTF-Validator-tests/base/data/mesh/invalid_attribute_escaped_name.gltf",
         {Outcome::load, "an attribute snell does not read"}},
        {"glTF-Validator-tests/base/data/mesh/invalid_indexed_attribute.gltf",
         {Outcome::load, "attributes snell does not read"}},
        {"glTF-Validator-tests/base/data/mesh/uv.gltf",
         {Outcome::load, "texture coordinates: snell averages textures"}},
        {"glTF-Validator-tests/base/data/mesh/unequal_joints.gltf", {Outcome::load, "skinning is ignored"}},
        {"glTF-Validator-tests/base/data/mesh/morph_attribute_invalid_count.gltf",
         {Outcome::load, "morph targets are ignored (warned)"}},
        {"glTF-Validator-tests/base/data/mesh/morph_attribute_no_base.gltf",
         {Outcome::load, "morph targets are ignored (warned)"}},
        {"glTF-Validator-tests/base/data/mesh/morph_position_accessor_no_bounds.gltf",
         {Outcome::load, "morph targets are ignored; bounds are computed"}},
        {"glTF-Validator-tests/base/data/mesh/morph_unequal_targets_count.gltf",
         {Outcome::load, "morph targets are ignored"}},
        {"glTF-Validator-tests/base/data/mesh/morph_weights_wrong_count.gltf",
         {Outcome::load, "morph weights are ignored"}},
        {"glTF-Validator-tests/base/data/mesh/position_accessor_no_bounds.gltf",
         {Outcome::load, "POSITION min/max are optional for snell: bounds are computed"}},
        {"glTF-Validator-tests/base/data/mesh_data/colors_non_clamped.gltf",
         {Outcome::load, "vertex colours are not read"}},
        {"glTF-Validator-tests/base/data/mesh_data/index_buffer_primitive_restart.gltf",
         {Outcome::load, "the restart value is an in-range index in a TRIANGLES list"}},
        {"glTF-Validator-tests/base/data/mesh_data/normals_tangents_non_unit_invalid_sign.gltf",
         {Outcome::load, "normals are renormalised; tangents are not read"}},
        {"glTF-Validator-tests/base/data/node/node_weights_invalid.gltf", {Outcome::load, "morph weights are ignored"}},
        {"glTF-Validator-tests/base/data/node/rotation_non_unit.gltf",
         {Outcome::load, "non-unit rotations are normalised with a warning"}},
        {"glTF-Validator-tests/base/data/node/weights_with_no_mesh.gltf", {Outcome::load, "morph weights are ignored"}},
        {"glTF-Validator-tests/base/data/root/extensions_non_objects.gltf",
         {Outcome::load, "tinygltf drops non-object extension values of objects snell does not read"}},
        {"glTF-Validator-tests/base/data/root/extensions_undeclared_wrong_pointer.gltf",
         {Outcome::load, "undeclared extension of an object snell does not read"}},
        {"glTF-Validator-tests/base/data/root/invalid_collection_type.gltf",
         {Outcome::load, "a wrong-typed collection snell does not read"}},
        {"glTF-Validator-tests/ext/KHR_lights_punctual/data/light/spot_invalid_angles.gltf",
         {Outcome::load, "a light no node uses is not read (snell checks the angles of the spot lights it renders)"}},
        {"glTF-Validator-tests/ext/KHR_lights_punctual/data/node/unexpected_extension.gltf",
         {Outcome::load, "the extension is read where snell expects it"}},
        {"glTF-Validator-tests/ext/KHR_materials_ior/data/material/unexpected_extension.gltf",
         {Outcome::load, "extension on an object snell does not read"}},
        {"glTF-Validator-tests/ext/KHR_materials_transmission/data/material/unexpected_extension.gltf",
         {Outcome::load, "extension on an object snell does not read"}},
        {"glTF-Validator-tests/ext/KHR_materials_volume/data/material/unexpected_extension.gltf",
         {Outcome::load, "extension on an object snell does not read"}},
    };
    return table;
}

/// tinygltf's models have no validator report: explicit expectations.
const std::map<std::string, Outcome>& tinygltf_expectations() {
    static const std::map<std::string, Outcome> table = {
        {"tinygltf-models/BoundsChecking/integer-out-of-bounds.gltf", Outcome::reject},
        {"tinygltf-models/BoundsChecking/invalid-buffer-index.gltf", Outcome::reject},
        {"tinygltf-models/BoundsChecking/invalid-buffer-view-index.gltf", Outcome::reject},
        {"tinygltf-models/BoundsChecking/invalid-primitive-indices.gltf", Outcome::reject},
        {"tinygltf-models/Cube/Cube.gltf", Outcome::load},
        {"tinygltf-models/regression/unassigned-skeleton.gltf", Outcome::load},
        {"tinygltf-models/regression/zero-sized-bin-chunk-issue-440.glb", Outcome::load},
    };
    return table;
}

void check_file(const std::string& rel, Outcome expected, const std::string& why) {
    std::string path = k_root + rel;
    try {
        Scene s = load_scene(path);
        EXPECT_EQ(expected, Outcome::load) << rel << " loaded but should be rejected (" << why << ")";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_EQ(expected, Outcome::reject) << rel << " rejected but should load (" << why << "): " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << "multi-line error for " << rel << ": " << m;
        EXPECT_EQ(m.rfind(path, 0), 0u) << "error does not name the file: " << m;
        EXPECT_GT(m.size(), path.size() + 4) << "error has no message: " << m;
    }
}

}  // namespace

TEST(ExternalFiles, ValidatorSuiteMatchesItsReports) {
    ASSERT_TRUE(fs::exists(k_root + "glTF-Validator-tests")) << "missing " << k_root << " (set SNELL_SHARED_DIR)";
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(k_root + "glTF-Validator-tests")) {
        std::string ext = e.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        std::string rel = fs::relative(e.path(), k_root).string();
        std::ifstream report(e.path().string() + ".report.json");
        ASSERT_TRUE(report) << "no report for " << rel;
        int errors = nlohmann::json::parse(report)["issues"]["numErrors"].get<int>();
        Outcome expected = errors == 0 ? Outcome::load : Outcome::reject;
        std::string why = errors == 0 ? "validator: valid" : "validator: " + std::to_string(errors) + " errors";
        if (auto d = deviations().find(rel); d != deviations().end()) {
            EXPECT_NE(d->second.outcome, expected) << rel << " is listed as a deviation but agrees with its report";
            expected = d->second.outcome;
            why = d->second.why;
        }
        check_file(rel, expected, why);
        ++files;
    }
    EXPECT_GT(files, 200);
    for (const auto& [rel, d] : deviations()) EXPECT_TRUE(fs::exists(k_root + rel)) << "stale deviation entry " << rel;
}

TEST(ExternalFiles, TinygltfModels) {
    for (const auto& [rel, expected] : tinygltf_expectations()) {
        ASSERT_TRUE(fs::exists(k_root + rel)) << rel;
        check_file(rel, expected, "tinygltf test model");
    }
}

TEST(ExternalFiles, SuzanneAsAMediumIsRefusedAsOpen) {
    // Blender's Suzanne has 84 boundary edges. Give it a medium material (in a copy of the file) and the
    // loader must name the problem: an open boundary.
    std::string dir = fs::temp_directory_path() / ("snell-suzanne-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(k_root + "BlenderIO-Suzanne"))
        fs::copy(e.path(), dir + "/" + e.path().filename().string());
    std::ifstream in(dir + "/02_suzanne.gltf");
    nlohmann::json doc = nlohmann::json::parse(in);
    doc["materials"][0]["extensions"] = {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                         {"KHR_materials_volume", {{"thicknessFactor", 1.0}}},
                                         {"SNELL_medium", {{"sigmaS", {1, 1, 1}}, {"sigmaA", {0, 0, 0}}, {"g", 0}}}};
    std::ofstream(dir + "/medium.gltf") << doc.dump();
    try {
        load_scene(dir + "/medium.gltf");
        FAIL() << "open Suzanne accepted as a medium";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("open"), std::string::npos) << m;
        EXPECT_NE(m.find("84 edges"), std::string::npos) << m;
    }
    // As an opaque surface (the file as shipped) it loads.
    EXPECT_EQ(load_scene(k_root + "BlenderIO-Suzanne/02_suzanne.gltf").triangle_count(), 3936u);
}

TEST(ExternalFiles, BlenderAndKhronosScenesLoad) {
    Scene att = load_scene(k_root + "BlenderIO-AttenuationTest/16_volume.gltf");
    EXPECT_GT(att.boundaries.size(), 10u);  // the blue-glass cubes are closed media
    Scene lights = load_scene(k_root + "Khronos-KHR_lights_punctual-example/lights.gltf");
    // The nodes use the directional and the point light (the spot light is in the list, used by no node).
    ASSERT_EQ(lights.lights.size(), 2u);
    const Light* point = nullptr;
    const Light* sun = nullptr;
    for (const Light& l : lights.lights) (l.type == LightType::directional ? sun : point) = &l;
    ASSERT_TRUE(point && sun);
    EXPECT_EQ(point->type, LightType::point);
    EXPECT_NEAR(point->intensity.x, 20.0, 1e-9);
    EXPECT_NEAR(sun->intensity.y, 3.0 * 0.9, 1e-9);  // lux · color
    EXPECT_NEAR(sun->direction.z, -1.0, 1e-12);      // an untransformed node shines along −Z
    EXPECT_EQ(light_kind(*sun), "directional");
}

}  // namespace snell
