// Test support: writes small glTF scenes (JSON with base64 data: buffers, or files on disk) so loader and
// renderer tests can build exactly the case they need (mirrored nodes, inside-out boxes, traversal URIs ...).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace snell::test {

/// A mesh: float positions, optional normals, uint32 indices.
struct TestMesh {
    std::vector<std::array<float, 3>> positions;
    std::vector<std::array<float, 3>> normals;  ///< empty: no NORMAL attribute
    std::vector<uint32_t> indices;
};

/// Axis-aligned box [lo, hi]³ with outward, counter-clockwise triangles (12 triangles, 8 shared vertices).
TestMesh box_mesh(std::array<float, 3> lo, std::array<float, 3> hi);
/// The same box with every triangle's winding reversed (inside-out).
TestMesh reversed(TestMesh m);
/// An open box: the box without its top two triangles.
TestMesh open_box_mesh(std::array<float, 3> lo, std::array<float, 3> hi);

struct TestNode {
    std::string name;
    int mesh = -1;                    ///< index into meshes
    int material = -1;                ///< material of that mesh's single primitive
    std::vector<double> translation;  ///< empty or 3
    std::vector<double> scale;        ///< empty or 3
    std::vector<double> rotation;     ///< empty or 4 (x, y, z, w)
    int light = -1;                   ///< KHR_lights_punctual index
    bool camera = false;              ///< attach camera 0
};

struct TestMaterial {
    std::string name;
    bool medium = false;        ///< transmission + volume (+ SNELL_medium)
    double transmission = 0.0;  ///< not a medium and > 0: a thin pane (KHR_materials_transmission + _ior, no volume)
    double ior = 1.5;
    std::array<double, 3> sigma_s{1, 1, 1};
    std::array<double, 3> sigma_a{0.1, 0.1, 0.1};
    double g = 0.0;
    std::array<double, 3> albedo{0.5, 0.5, 0.5};
};

struct TestLight {
    double intensity = 10.0;
    double radius = 0.0;
    std::string type = "point";  ///< KHR_lights_punctual type: point, directional, spot (or anything, for errors)
    std::vector<double> spot;    ///< spot: empty (an empty spot object: the defaults) or {inner, outer}ConeAngle
};

struct TestScene {
    std::vector<TestMesh> meshes;
    std::vector<TestMaterial> materials;
    std::vector<TestNode> nodes;
    std::vector<TestLight> lights;
    double camera_yfov = 0.6;
    /// External buffer file name; empty embeds the buffer as a base64 data: URI.
    std::string buffer_uri;
};

/// The glTF JSON text; when `buffer_uri` is set, `bin_out` receives the bytes to write to that file.
std::string to_gltf_json(const TestScene& scene, std::vector<uint8_t>* bin_out = nullptr);

/// Writes scene.gltf (and its .bin when external) into `dir`; returns the .gltf path.
std::string write_gltf(const TestScene& scene, const std::string& dir, const std::string& name = "scene.gltf");

/// A fresh empty folder under the system temp dir, unique per call.
std::string make_temp_dir(const std::string& tag);

/// A typical valid scene: a glass box (medium) with a light above and a camera in front.
TestScene glass_box_scene();

}  // namespace snell::test
