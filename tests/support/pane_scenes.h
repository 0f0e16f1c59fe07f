// Test support for the thin-pane tests (CPU and Vulkan): small scenes of a lit scattering box with and without a thin
// pane (in front of the camera, between the box and the light, as a mirror, lit from the front, all together), written
// as glTF and loaded, the per-pixel factor a pane seen by the camera applies (its F at each pixel's angle), and the
// negative-control threshold of the CPU and Vulkan pane tests.
#pragma once

#include "core/optics.h"
#include "scene/gltf_loader.h"
#include "settings/render_settings.h"
#include "tests/support/gltf_writer.h"
#include "tests/support/image_stats.h"

#include <cmath>
#include <functional>
#include <string>

namespace snell::test {

/// The panes of these scenes: a high index so that F (0.18 at normal incidence) and t·(1 − F) are far from 0, 1 and t.
inline constexpr double k_pane_ior = 2.5;
inline constexpr double k_pane_transmission = 0.75;

/// The camera of every pane scene: at (0, 0, z) looking along −Z, vertical field of view 0.5 rad.
inline TestNode pane_camera(double z = 3.0) {
    TestNode cam;
    cam.name = "camera";
    cam.camera = true;
    cam.translation = {0, 0, z};
    return cam;
}

/// A quad in the plane through `center` spanned by the unit axes u and v, half-sizes (hu, hv), wound so that its
/// normal is u × v.
inline TestMesh quad_mesh(std::array<float, 3> center, std::array<float, 3> u, std::array<float, 3> v, float hu,
                          float hv) {
    TestMesh m;
    for (float su : {-1.0f, 1.0f})
        for (float sv : {-1.0f, 1.0f})
            m.positions.push_back({center[0] + su * hu * u[0] + sv * hv * v[0],
                                   center[1] + su * hu * u[1] + sv * hv * v[1],
                                   center[2] + su * hu * u[2] + sv * hv * v[2]});
    // Vertices (−,−), (−,+), (+,−), (+,+): counter-clockwise about u × v.
    m.indices = {0, 2, 3, 0, 3, 1};
    return m;
}

/// Builds scenes around a scattering box [−0.5, 0.5]³ (η 1.3, flat and convex) one node at a time.
struct PaneSceneBuilder {
    TestScene s;

    explicit PaneSceneBuilder(double box_z = 0.0, double camera_z = 3.0) {
        s.camera_yfov = 0.5;
        TestMaterial medium;
        medium.name = "medium";
        medium.medium = true;
        medium.ior = 1.3;
        medium.sigma_s = {2.0, 1.5, 1.0};
        medium.sigma_a = {0.1, 0.1, 0.1};
        s.materials.push_back(medium);
        s.meshes.push_back(box_mesh({-0.5f, -0.5f, float(box_z) - 0.5f}, {0.5f, 0.5f, float(box_z) + 0.5f}));
        TestNode box;
        box.name = "box";
        box.mesh = 0, box.material = 0;
        s.nodes.push_back(box);
        s.nodes.push_back(pane_camera(camera_z));
    }
    /// A quad of material `m` (a pane when m.transmission > 0, else opaque).
    PaneSceneBuilder& quad(const TestMaterial& m, const TestMesh& mesh) {
        s.materials.push_back(m);
        s.meshes.push_back(mesh);
        TestNode n;
        n.name = m.name;
        n.mesh = int(s.meshes.size()) - 1, n.material = int(s.materials.size()) - 1;
        s.nodes.push_back(n);
        return *this;
    }
    PaneSceneBuilder& point_light(std::vector<double> at, double intensity, double radius = 0.0) {
        TestLight l;
        l.intensity = intensity, l.radius = radius;
        s.lights.push_back(l);
        TestNode n;
        n.name = "light";
        n.light = int(s.lights.size()) - 1;
        n.translation = std::move(at);
        s.nodes.push_back(n);
        return *this;
    }
    /// A directional light (irradiance E) travelling along −(sin a, cos a, 0): from above, tilted by a towards +x.
    PaneSceneBuilder& sun(double a, double irradiance) {
        TestLight l;
        l.type = "directional";
        l.intensity = irradiance;
        s.lights.push_back(l);
        TestNode n;
        n.name = "sun";
        n.light = int(s.lights.size()) - 1;
        // The node's −Z turned onto d = (−sin a, −cos a, 0): a quarter turn about (0,0,−1) × d = (−cos a, sin a, 0).
        const double h = std::sqrt(0.5);
        n.rotation = {-std::cos(a) * h, std::sin(a) * h, 0.0, h};
        s.nodes.push_back(n);
        return *this;
    }
    Scene load(const std::string& tag) const { return load_scene(write_gltf(s, make_temp_dir(tag))); }
};

/// A thin-pane material (albedo 0 unless given: no diffuse base to light).
inline TestMaterial pane_material(double transmission = k_pane_transmission, double ior = k_pane_ior,
                                  double albedo = 0.0) {
    TestMaterial m;
    m.name = "pane";
    m.transmission = transmission, m.ior = ior;
    m.albedo = {albedo, albedo, albedo};
    return m;
}

/// The Fresnel reflectance of the pane scenes' glass at angle θ to the normal (cos_i = cos θ).
inline double pane_fresnel(double cos_i, double ior = k_pane_ior) { return pane_split(cos_i, ior, 1.0).reflect; }

/// The sun's tilt in the shadow scenes: the pane is crossed at 40° (F = 0.199 at ior 2.5).
inline constexpr double k_sun_tilt = 0.6981317007977318;

/// Front: a pane at z = 1.5 covering the view between the camera and the box, lit by a point light beside the box
/// (its light reaches the box without crossing the pane). Seen through the pane, each pixel carries t·(1 − F(θ)).
inline Scene front_scene(bool pane) {
    PaneSceneBuilder b;
    b.point_light({0.8, 2.0, 0.3}, 30.0);
    if (pane) b.quad(pane_material(), quad_mesh({0, 0, 1.5f}, {1, 0, 0}, {0, 1, 0}, 1.5f, 1.5f));
    return b.load(pane ? "pane-front" : "pane-front-none");
}

/// Shadow: the sun through a horizontal pane at y = 1 above the box (every connection crosses it at k_sun_tilt, and
/// the camera sees the box without it); or a sphere light in the sun's direction 4 units from the box (pathtrace
/// needs one), whose rays cross the pane within ±12° of the tilt.
inline Scene shadow_scene(bool pane, bool sphere_light = false) {
    PaneSceneBuilder b;
    if (sphere_light) b.point_light({4 * std::sin(k_sun_tilt), 4 * std::cos(k_sun_tilt), 0.0}, 48.0, 0.8);
    else b.sun(k_sun_tilt, 3.0);
    if (pane) b.quad(pane_material(), quad_mesh({0, 1.0f, 0}, {0, 0, 1}, {1, 0, 0}, 1.2f, 4.0f));
    return b.load(pane ? "pane-shadow" : "pane-shadow-none");
}

/// Mirror: the camera at z = 1.5 faces a pane at z = 0 with the lit box behind the camera (at z = 3, out of view),
/// so it sees the box only in the pane; `mirrored` is the same world reflected in the pane's plane without the pane
/// (box at z = −3, light mirrored), which the camera sees directly. The pane scene is F(θ) times the mirrored one.
inline Scene mirror_scene(bool mirrored) {
    PaneSceneBuilder b(mirrored ? -3.0 : 3.0, 1.5);
    b.point_light({0.8, 2.0, mirrored ? -3.2 : 3.2}, 30.0);
    if (!mirrored) b.quad(pane_material(), quad_mesh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 3.0f, 3.0f));
    return b.load(mirrored ? "pane-mirrored" : "pane-mirror");
}

/// Diffuse: a quad at z = 0 covering the view (albedo 0.6), as a pane (t = 0.4) or opaque, lit by a point light on
/// the camera's side, nothing else: the pane is (1 − t)(1 − F(θ)) times the opaque quad.
inline Scene diffuse_scene(bool pane) {
    TestScene s;
    s.camera_yfov = 0.5;
    s.nodes.push_back(pane_camera());
    TestMaterial m = pane ? pane_material(0.4, k_pane_ior, 0.6) : TestMaterial{};
    if (!pane) m.name = "opaque", m.albedo = {0.6, 0.6, 0.6};
    s.materials.push_back(m);
    s.meshes.push_back(quad_mesh({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1.0f, 1.0f));
    TestNode q;
    q.name = "quad", q.mesh = 0, q.material = 0;
    s.nodes.push_back(q);
    s.lights.push_back(TestLight{5.0, 0.0, "point", {}});
    TestNode l;
    l.name = "light", l.light = 0, l.translation = {0.5, 0.8, 1.5};
    s.nodes.push_back(l);
    return load_scene(write_gltf(s, make_temp_dir(pane ? "pane-diffuse" : "pane-diffuse-opaque")));
}

/// Window: all at once — the sun through the horizontal pane, and a front pane (t 0.6, ior 1.5, albedo 0.5) lit from
/// the camera's side by a point light whose light reaches the box through it (CPU against Vulkan).
inline Scene window_scene() {
    PaneSceneBuilder b;
    b.sun(k_sun_tilt, 3.0).point_light({0.6, 0.6, 2.2}, 4.0);
    b.quad(pane_material(), quad_mesh({0, 1.0f, 0}, {0, 0, 1}, {1, 0, 0}, 1.2f, 4.0f));
    TestMaterial front = pane_material(0.6, 1.5, 0.5);
    front.name = "front pane";
    b.quad(front, quad_mesh({0, 0, 1.5f}, {1, 0, 0}, {0, 1, 0}, 1.5f, 1.5f));
    return b.load("pane-window");
}

/// `r` with pixel (x, y) multiplied by factor(cos θ) — θ the angle between the camera ray through the pixel's centre
/// and the unit normal n — and its variance by the square: what a render through a pane of that per-angle factor
/// should be. Pixels are 0.03 rad across here, over which F changes by < 1e-4 (relative) near the view axis.
inline RenderResult scaled_per_pixel(const RenderResult& r, const Scene& scene, glm::dvec3 n,
                                     const std::function<double(double)>& factor) {
    RenderResult out = r;
    const int w = r.mean.width, h = r.mean.height;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec3 d = scene.camera.ray_direction((x + 0.5) / w, (y + 0.5) / h, double(w) / h);
            const double k = factor(std::abs(glm::dot(d, n)));
            for (int c = 0; c < 3; ++c) {
                const size_t i = (size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c);
                out.mean.rgb[i] = float(k * r.mean.rgb[i]);
                out.variance.rgb[i] = float(k * k * r.variance.rgb[i]);
            }
        }
    return out;
}

/// |z| of a's image mean against b's scaled by `scale` (or against b as it is). A negative control — the render
/// against what a wrong model predicts — must give |z| > k_control_z: expect_same_light rejects a channel at 4
/// standard errors, and mean_z divides by the sum of the channels' errors, which is at least their quadrature sum
/// (it understates |z|), so 6 puts the wrong model outside the test's tolerance with 2 standard errors to spare.
inline double z_against(const RenderResult& a, const RenderResult& b, double scale = 1.0) {
    return std::abs(mean_z(a, b, scale));
}
inline constexpr double k_control_z = 6.0;

/// The renders through a pane of what the camera sees behind it, with their per-pixel factor t·(1 − F).
inline double through_pane(double cos_i) { return k_pane_transmission * (1.0 - pane_fresnel(cos_i)); }
/// The swapped model's factor, t·F (the reflected part passed instead of the transmitted one): a negative control.
inline double swapped(double cos_i) { return k_pane_transmission * pane_fresnel(cos_i); }

}  // namespace snell::test
