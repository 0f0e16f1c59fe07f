// Test support: a minimal glTF writer (see gltf_writer.h).
#include "tests/support/gltf_writer.h"

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace snell::test {

TestMesh box_mesh(std::array<float, 3> lo, std::array<float, 3> hi) {
    TestMesh m;
    for (int i = 0; i < 8; ++i)
        m.positions.push_back({i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]});
    // Each face as two counter-clockwise triangles seen from outside.
    const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
        m.indices.insert(m.indices.end(), {f[0], f[1], f[2]});
        m.indices.insert(m.indices.end(), {f[0], f[2], f[3]});
    }
    return m;
}

TestMesh reversed(TestMesh m) {
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
    return m;
}

TestMesh open_box_mesh(std::array<float, 3> lo, std::array<float, 3> hi) {
    TestMesh m = box_mesh(lo, hi);
    m.indices.erase(m.indices.begin() + 6, m.indices.begin() + 12);  // drop the +z face
    return m;
}

namespace {

std::string base64(const std::vector<uint8_t>& data) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < data.size(); i += 3) {
        uint32_t v = (uint32_t(data[i]) << 16) | (uint32_t(data[i + 1]) << 8) | data[i + 2];
        out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += k[v & 63];
    }
    if (i + 1 == data.size()) {
        uint32_t v = uint32_t(data[i]) << 16;
        out += k[v >> 18], out += k[(v >> 12) & 63], out += "==";
    } else if (i + 2 == data.size()) {
        uint32_t v = (uint32_t(data[i]) << 16) | (uint32_t(data[i + 1]) << 8);
        out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += "=";
    }
    return out;
}

template <typename T> void append(std::vector<uint8_t>& buf, const T* p, size_t count) {
    const auto* b = reinterpret_cast<const uint8_t*>(p);
    buf.insert(buf.end(), b, b + count * sizeof(T));
}

std::string arr(const std::vector<double>& v) {
    std::ostringstream s;
    s.precision(17);
    s << "[";
    for (size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
    s << "]";
    return s.str();
}

}  // namespace

std::string to_gltf_json(const TestScene& sc, std::vector<uint8_t>* bin_out) {
    std::vector<uint8_t> buf;
    std::ostringstream views, accessors;
    std::vector<std::array<int, 3>> mesh_acc;  // (POSITION, NORMAL or -1, indices) accessor per mesh
    int view = 0, acc = 0;
    for (size_t mi = 0; mi < sc.meshes.size(); ++mi) {
        const TestMesh& m = sc.meshes[mi];
        auto add_vec3 = [&](const std::vector<std::array<float, 3>>& v, bool minmax) {
            size_t off = buf.size();
            append(buf, v.data()->data(), v.size() * 3);
            views << (view ? "," : "") << "{\"buffer\":0,\"byteOffset\":" << off << ",\"byteLength\":" << v.size() * 12
                  << "}";
            std::array<double, 3> lo{1e30, 1e30, 1e30}, hi{-1e30, -1e30, -1e30};
            for (const auto& p : v)
                for (int k = 0; k < 3; ++k)
                    lo[size_t(k)] = std::min(lo[size_t(k)], double(p[size_t(k)])),
                    hi[size_t(k)] = std::max(hi[size_t(k)], double(p[size_t(k)]));
            accessors << (acc ? "," : "") << "{\"bufferView\":" << view
                      << ",\"componentType\":5126,\"count\":" << v.size() << ",\"type\":\"VEC3\"";
            if (minmax)
                accessors << ",\"min\":" << arr({lo[0], lo[1], lo[2]}) << ",\"max\":" << arr({hi[0], hi[1], hi[2]});
            accessors << "}";
            ++view;
            return acc++;
        };
        int pos = add_vec3(m.positions, true);
        int nrm = m.normals.empty() ? -1 : add_vec3(m.normals, false);
        size_t off = buf.size();
        append(buf, m.indices.data(), m.indices.size());
        views << ",{\"buffer\":0,\"byteOffset\":" << off << ",\"byteLength\":" << m.indices.size() * 4 << "}";
        accessors << ",{\"bufferView\":" << view++ << ",\"componentType\":5125,\"count\":" << m.indices.size()
                  << ",\"type\":\"SCALAR\"}";
        mesh_acc.push_back({pos, nrm, acc++});
    }
    std::ostringstream j;
    j.precision(17);
    j << "{\"asset\":{\"version\":\"2.0\",\"generator\":\"snell tests\"},";
    j << "\"extensionsUsed\":[\"KHR_materials_ior\",\"KHR_materials_transmission\",\"KHR_materials_volume\","
         "\"KHR_lights_punctual\",\"SNELL_medium\",\"SNELL_light_sphere\"],";
    j << "\"scene\":0,\"scenes\":[{\"nodes\":[";
    for (size_t i = 0; i < sc.nodes.size(); ++i) j << (i ? "," : "") << i;
    j << "]}],\"nodes\":[";
    std::ostringstream mesh_json;
    int mesh_count = 0;
    for (size_t i = 0; i < sc.nodes.size(); ++i) {
        const TestNode& n = sc.nodes[i];
        j << (i ? "," : "") << "{\"name\":\"" << n.name << "\"";
        if (n.mesh >= 0) {
            const auto& a = mesh_acc[size_t(n.mesh)];
            mesh_json << (mesh_count ? "," : "") << "{\"primitives\":[{\"attributes\":{\"POSITION\":" << a[0];
            if (a[1] >= 0) mesh_json << ",\"NORMAL\":" << a[1];
            mesh_json << "},\"indices\":" << a[2];
            if (n.material >= 0) mesh_json << ",\"material\":" << n.material;
            mesh_json << "}]}";
            j << ",\"mesh\":" << mesh_count++;
        }
        if (!n.translation.empty()) j << ",\"translation\":" << arr(n.translation);
        if (!n.rotation.empty()) j << ",\"rotation\":" << arr(n.rotation);
        if (!n.scale.empty()) j << ",\"scale\":" << arr(n.scale);
        if (n.camera) j << ",\"camera\":0";
        if (n.light >= 0) j << ",\"extensions\":{\"KHR_lights_punctual\":{\"light\":" << n.light << "}}";
        j << "}";
    }
    j << "],\"meshes\":[" << mesh_json.str() << "],\"materials\":[";
    for (size_t i = 0; i < sc.materials.size(); ++i) {
        const TestMaterial& m = sc.materials[i];
        j << (i ? "," : "") << "{\"name\":\"" << m.name
          << "\",\"pbrMetallicRoughness\":{\"baseColorFactor\":" << arr({m.albedo[0], m.albedo[1], m.albedo[2], 1.0})
          << ",\"metallicFactor\":0}";
        if (m.medium)
            j << ",\"extensions\":{\"KHR_materials_ior\":{\"ior\":" << m.ior
              << "},\"KHR_materials_transmission\":{\"transmissionFactor\":1},\"KHR_materials_volume\":{\"thicknessFactor\":1},"
                 "\"SNELL_medium\":{\"sigmaS\":"
              << arr({m.sigma_s[0], m.sigma_s[1], m.sigma_s[2]})
              << ",\"sigmaA\":" << arr({m.sigma_a[0], m.sigma_a[1], m.sigma_a[2]}) << ",\"g\":" << m.g << "}}";
        else if (m.transmission > 0)
            j << ",\"extensions\":{\"KHR_materials_ior\":{\"ior\":" << m.ior
              << "},\"KHR_materials_transmission\":{\"transmissionFactor\":" << m.transmission << "}}";
        j << "}";
    }
    j << "],\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":" << sc.camera_yfov
      << ",\"aspectRatio\":1.0,\"znear\":0.001}}],";
    j << "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[";
    for (size_t i = 0; i < sc.lights.size(); ++i) {
        j << (i ? "," : "") << "{\"type\":\"" << sc.lights[i].type
          << "\",\"color\":[1,1,1],\"intensity\":" << sc.lights[i].intensity;
        if (sc.lights[i].spot.size() == 2)
            j << ",\"spot\":{\"innerConeAngle\":" << sc.lights[i].spot[0]
              << ",\"outerConeAngle\":" << sc.lights[i].spot[1] << "}";
        else if (sc.lights[i].type == "spot")
            j << ",\"spot\":{}";  // required for spot lights (tinygltf refuses the file without it)
        if (sc.lights[i].radius > 0)
            j << ",\"extensions\":{\"SNELL_light_sphere\":{\"radius\":" << sc.lights[i].radius << "}}";
        j << "}";
    }
    j << "]}},";
    j << "\"accessors\":[" << accessors.str() << "],\"bufferViews\":[" << views.str() << "],";
    j << "\"buffers\":[{\"byteLength\":" << buf.size() << ",\"uri\":\"";
    if (sc.buffer_uri.empty()) j << "data:application/octet-stream;base64," << base64(buf);
    else j << sc.buffer_uri;
    j << "\"}]}";
    if (bin_out) *bin_out = buf;
    return j.str();
}

std::string write_gltf(const TestScene& scene, const std::string& dir, const std::string& name) {
    std::vector<uint8_t> bin;
    std::string json = to_gltf_json(scene, &bin);
    std::filesystem::create_directories(dir);
    std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << json;
    if (!scene.buffer_uri.empty() && scene.buffer_uri.find("..") == std::string::npos && scene.buffer_uri[0] != '/' &&
        scene.buffer_uri.find(':') == std::string::npos) {
        std::ofstream f(dir + "/" + scene.buffer_uri, std::ios::binary);
        f.write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
    }
    return path;
}

std::string make_temp_dir(const std::string& tag) {
    static std::atomic<int> counter{0};
    auto dir = std::filesystem::temp_directory_path() /
               ("snell-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

TestScene glass_box_scene() {
    TestScene s;
    s.meshes.push_back(box_mesh({-1, -1, -1}, {1, 1, 1}));
    TestMaterial glass;
    glass.name = "glass";
    glass.medium = true;
    s.materials.push_back(glass);
    TestNode box;
    box.name = "box";
    box.mesh = 0;
    box.material = 0;
    s.nodes.push_back(box);
    TestNode light;
    light.name = "light";
    light.translation = {0.5, 0.3, 4.0};
    light.light = 0;
    s.nodes.push_back(light);
    TestNode cam;
    cam.name = "camera";
    cam.translation = {0, 0, 6};
    cam.camera = true;
    s.nodes.push_back(cam);
    s.lights.push_back({});
    return s;
}

}  // namespace snell::test
