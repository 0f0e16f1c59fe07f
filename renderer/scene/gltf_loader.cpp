// glTF entry points: file reading with caps, GLB container checks, URI policy, sandboxed tinygltf parsing.
//
// tinygltf 2.7 follows "../" and absolute URIs and also searches the current directory, so every external read
// goes through file-system callbacks that resolve the real path and refuse anything outside the scene's folder;
// the URIs are also checked up front so the error names the element.
#include "scene/gltf_loader.h"

#include "scene/default_light.h"
#include "scene/gltf_internal.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <tiny_gltf.h>

#include <stb_image.h>

namespace fs = std::filesystem;

namespace snell {

namespace {

using gltf_detail::Context;

/// Collapses a multi-line library message into one line.
std::string one_line(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ';';
    if (s.size() > 300) s = s.substr(0, 300) + "...";
    return s;
}

std::string percent_decode(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit((unsigned char)s[i + 1]) &&
            std::isxdigit((unsigned char)s[i + 2])) {
            out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

/// The URI policy of scene-format.md: data: URIs, or relative paths that stay inside the scene folder.
void check_uri(const Context& ctx, const std::string& element, const std::string& uri) {
    if (uri.rfind("data:", 0) == 0) return;
    std::string path = percent_decode(uri);
    if (path.empty()) ctx.error(element, "empty uri");
    if (path.find('\0') != std::string::npos) ctx.error(element, "uri contains a NUL byte");
    auto colon = path.find(':');
    auto slash = path.find('/');
    if (colon != std::string::npos && (slash == std::string::npos || colon < slash))
        ctx.error(element, "uri '" + uri + "' has a scheme; only relative paths and data: URIs are allowed");
    if (path[0] == '/' || path[0] == '\\') ctx.error(element, "absolute uri '" + uri + "' is not allowed");
    if (path.find('\\') != std::string::npos) ctx.error(element, "uri '" + uri + "' contains a backslash");
    size_t start = 0;
    while (start <= path.size()) {
        size_t end = path.find('/', start);
        if (end == std::string::npos) end = path.size();
        if (path.compare(start, end - start, "..") == 0)
            ctx.error(element, "uri '" + uri + "' leaves the scene folder ('..')");
        start = end + 1;
    }
}

/// The extensions snell reads (scene-format.md). tinygltf 2.7 drops an extension whose value is not a JSON
/// object, and every extension of an `extensions` member that is not one, without a word: the loader then
/// took a SNELL_medium of 3 for "no medium" (σ_s = 0), a KHR_materials_ior of "1.7" for the default 1.5.
const char* const k_known_extensions[] = {
    "KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior", "KHR_materials_volume_scatter",
    "KHR_lights_punctual",        "SNELL_medium",         "SNELL_light_sphere"};

/// Refuses, naming the element by its JSON path, an `extensions` member that is not an object, or one holding
/// a known extension whose value is not an object, anywhere in the document (materials, nodes, the root,
/// lights inside the root's KHR_lights_punctual). `extras` are the application's own and are not looked into;
/// unknown extensions are ignored as a whole, their type included. An explicit stack: the JSON may nest
/// deeply.
void check_extension_types(const Context& ctx, const nlohmann::json& doc) {
    // Every container visited, with its parent and its step from it (".key" or "[i]"): the path is spelled
    // out only for an error, so a deep nest costs linear time and memory, not a path string per level.
    struct Visit {
        const nlohmann::json* value;
        size_t parent;
        std::string step;
    };
    constexpr size_t k_none = ~size_t(0);
    std::vector<Visit> visits = {{&doc, k_none, ""}};
    std::vector<size_t> pending = {0};
    auto path = [&](size_t v, std::string tail) {
        for (; v != k_none; v = visits[v].parent) tail = visits[v].step + tail;
        return tail[0] == '.' ? tail.substr(1) : tail;
    };
    auto visit = [&](const nlohmann::json& child, size_t parent, std::string step) {
        if (!child.is_object() && !child.is_array()) return;  // a scalar holds no extensions
        visits.push_back({&child, parent, std::move(step)});
        pending.push_back(visits.size() - 1);
    };
    while (!pending.empty()) {
        const size_t v = pending.back();
        pending.pop_back();
        const nlohmann::json& value = *visits[v].value;
        if (value.is_array()) {
            for (size_t i = 0; i < value.size(); ++i) visit(value[i], v, "[" + std::to_string(i) + "]");
            continue;
        }
        if (auto ext = value.find("extensions"); ext != value.end()) {
            auto not_an_object = [&](const std::string& tail, const nlohmann::json& bad) {
                std::string type = bad.type_name();
                if (type != "null") type = (type == "array" ? "an " : "a ") + type;
                ctx.error(path(v, tail), "is not an object (it is " + type + ")");
            };
            if (!ext->is_object()) not_an_object(".extensions", *ext);
            for (const char* name : k_known_extensions)
                if (auto it = ext->find(name); it != ext->end() && !it->is_object())
                    not_an_object(std::string(".extensions.") + name, *it);
        }
        for (auto it = value.begin(); it != value.end(); ++it)
            if (it.key() != "extras") visit(it.value(), v, "." + it.key());
    }
}

/// Checks the document before tinygltf parses it: extension value types (check_extension_types), nodes with
/// both a matrix and TRS, and every buffers[i].uri and images[i].uri before tinygltf touches the file system.
void prescan(const Context& ctx, const char* json, size_t size) {
    nlohmann::json doc = nlohmann::json::parse(json, json + size, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) ctx.error("", "invalid JSON");
    if (!doc.is_object()) ctx.error("", "the top-level JSON value is not an object");
    check_extension_types(ctx, doc);
    // tinygltf 2.7 silently drops translation/rotation/scale when a node also has a matrix.
    if (auto nodes = doc.find("nodes"); nodes != doc.end() && nodes->is_array())
        for (size_t i = 0; i < nodes->size(); ++i) {
            const auto& n = (*nodes)[i];
            if (n.is_object() && n.contains("matrix") &&
                (n.contains("translation") || n.contains("rotation") || n.contains("scale")))
                ctx.error("nodes[" + std::to_string(i) + "]", "has both matrix and translation/rotation/scale");
        }
    for (const char* key : {"buffers", "images"}) {
        auto it = doc.find(key);
        if (it == doc.end() || !it->is_array()) continue;
        for (size_t i = 0; i < it->size(); ++i) {
            const auto& entry = (*it)[i];
            if (!entry.is_object()) continue;
            auto u = entry.find("uri");
            if (u == entry.end()) continue;
            std::string element = std::string(key) + "[" + std::to_string(i) + "].uri";
            if (!u->is_string()) ctx.error(element, "uri is not a string");
            check_uri(ctx, element, u->get<std::string>());
        }
    }
}

uint32_t read_u32(const uint8_t* p) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

constexpr uint32_t k_glb_magic = 0x46546C67u;  // "glTF"
constexpr uint32_t k_chunk_json = 0x4E4F534Au;
constexpr uint32_t k_chunk_bin = 0x004E4942u;

/// Validates the GLB container (header, chunk bounds, order and alignment) and returns a clean copy holding only
/// the JSON chunk and the first BIN chunk, which is all tinygltf 2.7 can parse safely. Unknown chunk types after
/// the JSON chunk are skipped, as the GLB specification requires.
std::vector<uint8_t> sanitize_glb(const Context& ctx, const uint8_t* data, size_t size, std::string& json_out) {
    if (size < 12) ctx.error("GLB header", "file is shorter than the 12-byte GLB header");
    if (read_u32(data) != k_glb_magic) ctx.error("GLB header", "bad magic (not a GLB file)");
    if (read_u32(data + 4) != 2)
        ctx.error("GLB header", "unsupported GLB version " + std::to_string(read_u32(data + 4)));
    size_t length = read_u32(data + 8);
    if (length > size)
        ctx.error("GLB header",
                  "declared length " + std::to_string(length) + " exceeds the file size " + std::to_string(size));
    if (length < 20)
        ctx.error("GLB header", "declared length " + std::to_string(length) + " leaves no room for a JSON chunk");
    size_t offset = 12;
    const uint8_t* json = nullptr;
    size_t json_len = 0;
    const uint8_t* bin = nullptr;
    size_t bin_len = 0;
    int chunk_index = 0;
    while (offset < length) {
        std::string element = "GLB chunk " + std::to_string(chunk_index);
        if (length - offset < 8) ctx.error(element, "truncated chunk header");
        size_t chunk_len = read_u32(data + offset);
        uint32_t type = read_u32(data + offset + 4);
        offset += 8;
        if (chunk_len > length - offset)
            ctx.error(element, "chunk length " + std::to_string(chunk_len) + " runs past the end of the file");
        if (chunk_len % 4 != 0)
            ctx.error(element, "chunk length " + std::to_string(chunk_len) + " is not a multiple of 4");
        if (chunk_index == 0) {
            if (type != k_chunk_json) ctx.error(element, "the first chunk is not JSON");
            if (chunk_len == 0) ctx.error(element, "empty JSON chunk");
            json = data + offset, json_len = chunk_len;
        } else if (type == k_chunk_json) {
            ctx.error(element, "a second JSON chunk");
        } else if (type == k_chunk_bin) {
            if (chunk_index != 1) ctx.error(element, "the BIN chunk must directly follow the JSON chunk");
            bin = data + offset, bin_len = chunk_len;
        }
        offset += chunk_len;
        ++chunk_index;
    }
    json_out.assign(reinterpret_cast<const char*>(json), json_len);
    // Rebuild: header + JSON chunk (+ BIN chunk).
    size_t total = 12 + 8 + json_len + (bin ? 8 + bin_len : 0);
    std::vector<uint8_t> out(total);
    auto put = [&](size_t at, uint32_t v) { std::memcpy(out.data() + at, &v, 4); };
    put(0, k_glb_magic), put(4, 2), put(8, uint32_t(total));
    put(12, uint32_t(json_len)), put(16, k_chunk_json);
    std::memcpy(out.data() + 20, json, json_len);
    if (bin) {
        put(20 + json_len, uint32_t(bin_len)), put(24 + json_len, k_chunk_bin);
        if (bin_len) std::memcpy(out.data() + 28 + json_len, bin, bin_len);
    }
    return out;
}

/// File-system sandbox for tinygltf: only regular files inside `root` (a canonical folder), under a size cap.
struct Sandbox {
    std::string root;  ///< canonical scene folder; empty refuses everything
    size_t max_bytes = 0;
};

bool resolve_inside(const Sandbox& box, const std::string& path, std::string& resolved) {
    if (box.root.empty() || path.empty()) return false;
    std::error_code ec;
    fs::path canon = fs::canonical(fs::path(path), ec);  // follows symlinks: the real target must be inside
    if (ec) return false;
    std::string s = canon.string();
    if (s.size() <= box.root.size() || s.compare(0, box.root.size(), box.root) != 0 || s[box.root.size()] != '/')
        return false;
    if (!fs::is_regular_file(canon, ec)) return false;
    resolved = s;
    return true;
}

bool sandbox_exists(const std::string& path, void* user) {
    std::string resolved;
    return resolve_inside(*static_cast<Sandbox*>(user), path, resolved);
}

std::string sandbox_expand(const std::string& path, void*) { return path; }

bool sandbox_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    const Sandbox& box = *static_cast<Sandbox*>(user);
    std::string resolved;
    if (!resolve_inside(box, path, resolved)) {
        if (err) *err = "refused: outside the scene folder or not a regular file";
        return false;
    }
    std::error_code ec;
    auto size = fs::file_size(resolved, ec);
    if (ec || size > box.max_bytes) {
        if (err) *err = "file too large or unreadable";
        return false;
    }
    std::ifstream f(resolved, std::ios::binary);
    out->resize(size_t(size));
    if (size) f.read(reinterpret_cast<char*>(out->data()), std::streamsize(size));
    if (!f) {
        if (err) *err = "read error";
        return false;
    }
    return true;
}

bool sandbox_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "snell never writes through the glTF loader";
    return false;
}

/// Decodes textures with stb_image under a pixel cap (replaces tinygltf's default loader).
struct ImageLimits {
    size_t max_pixels;
};

bool load_image_capped(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                       const unsigned char* bytes, int size, void* user) {
    const auto* lim = static_cast<const ImageLimits*>(user);
    static const unsigned char png_magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (size < 8 || std::memcmp(bytes, png_magic, 8) != 0) {
        // Not PNG (JPEG is not decoded, see third_party/stb_impl.cpp): keep it undecoded; materials using it
        // fall back to their factors with a warning.
        image->width = image->height = 0;
        image->image.clear();
        return true;
    }
    int w = 0, h = 0, comp = 0;
    if (!stbi_info_from_memory(bytes, size, &w, &h, &comp) || w <= 0 || h <= 0 ||
        size_t(w) * size_t(h) > lim->max_pixels) {
        if (err) *err += "images[" + std::to_string(index) + "]: not a decodable PNG/JPEG within the size cap\n";
        return false;
    }
    unsigned char* px = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
    if (!px) {
        if (err) *err += "images[" + std::to_string(index) + "]: decode failed\n";
        return false;
    }
    image->width = w, image->height = h, image->component = 4, image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.assign(px, px + size_t(w) * size_t(h) * 4);
    stbi_image_free(px);
    return true;
}

Scene parse(const uint8_t* data, size_t size, const std::string& name, bool binary, const std::string& base_dir,
            const LoadLimits& limits, const LoadOptions& options) {
    Scene scene;
    scene.source = name;
    Context ctx;
    ctx.file = name;
    ctx.limits = limits;
    ctx.scene = &scene;

    if (size > limits.max_file_bytes)
        ctx.error("", "file exceeds the " + std::to_string(limits.max_file_bytes) + "-byte cap");
    std::string json;
    std::vector<uint8_t> glb;
    if (binary) glb = sanitize_glb(ctx, data, size, json);
    else json.assign(reinterpret_cast<const char*>(data), size);
    prescan(ctx, json.data(), json.size());

    Sandbox box;
    box.max_bytes = limits.max_file_bytes;
    if (!base_dir.empty()) {
        std::error_code ec;
        fs::path canon = fs::canonical(fs::path(base_dir), ec);
        if (!ec) box.root = canon.string();
    }
    ImageLimits image_limits{limits.max_image_pixels};

    tinygltf::TinyGLTF loader;
    tinygltf::FsCallbacks callbacks{&sandbox_exists, &sandbox_expand, &sandbox_read, &sandbox_write, &box};
    loader.SetFsCallbacks(callbacks);
    loader.SetImageLoader(&load_image_capped, &image_limits);
    tinygltf::Model model;
    std::string err, warn;
    // tinygltf joins base_dir and the uri itself; give it the real folder (or a path that resolves nowhere).
    std::string search_dir = box.root.empty() ? std::string("/nonexistent-snell-sandbox") : box.root;
    bool ok = false;
    try {
        ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, glb.data(), unsigned(glb.size()), search_dir)
                    : loader.LoadASCIIFromString(&model, &err, &warn, json.data(), unsigned(json.size()), search_dir);
    } catch (const std::exception& e) {
        // tinygltf 2.8 indexes some malformed inputs with vector::at (a GLB buffer 0 of byteLength 0 over a BIN
        // chunk: fuzz regression glb-empty-bin-buffer); any such throw is a malformed file, not a crash.
        ctx.error("", std::string("glTF parse error: malformed file (") + one_line(e.what()) + ")");
    }
    if (!ok || !err.empty()) ctx.error("", "glTF parse error: " + one_line(err.empty() ? "unknown" : err));
    if (!warn.empty()) ctx.warn("tinygltf: " + one_line(warn));

    gltf_detail::convert_model(ctx, model);
    gltf_detail::validate_scene(ctx);
    if (options.default_light) add_default_light(scene);
    if (scene.lights.empty() && !scene.triangles.empty())
        ctx.warn("the scene has no light snell renders: renders will be black");
    return scene;
}

}  // namespace

Scene load_scene(const std::string& path, const LoadLimits& limits, const LoadOptions& options) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path + ": file not found");
    if (!fs::is_regular_file(path, ec)) throw Error(path + ": not a regular file");
    auto size = fs::file_size(path, ec);
    if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
    if (size > limits.max_file_bytes) throw Error(path + ": file exceeds the size cap");
    std::ifstream f(path, std::ios::binary);
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    if (size) f.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size));
    if (!f) throw Error(path + ": cannot read");
    bool binary = bytes.size() >= 4 && read_u32(bytes.data()) == k_glb_magic;
    std::string dir = fs::path(path).parent_path().string();
    if (dir.empty()) dir = ".";
    return parse(bytes.data(), bytes.size(), path, binary, dir, limits, options);
}

Scene load_scene_from_memory(const uint8_t* data, size_t size, const std::string& name, bool binary,
                             const std::string& base_dir, const LoadLimits& limits, const LoadOptions& options) {
    return parse(data, size, name, binary, base_dir, limits, options);
}

}  // namespace snell
