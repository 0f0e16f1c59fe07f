// Image file formats: EXR through tinyexr, PFM by hand, PNG through stb_image_write; all writes atomic.
#include "core/image.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include <stb_image.h>
#include <stb_image_write.h>
#include <tinyexr.h>

namespace snell {

glm::dvec3 Image::mean() const {
    glm::dvec3 sum(0.0);
    for (size_t i = 0; i < pixel_count(); ++i) sum += glm::dvec3(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    return pixel_count() ? sum / double(pixel_count()) : sum;
}

ToneMapper parse_tone_mapper(const std::string& name) {
    if (name == "pbr-neutral") return ToneMapper::pbr_neutral;
    if (name == "aces") return ToneMapper::aces;
    if (name == "linear") return ToneMapper::linear;
    throw Error("unknown tone mapper '" + name + "' (expected pbr-neutral, aces or linear)");
}

const char* tone_mapper_name(ToneMapper t) {
    switch (t) {
    case ToneMapper::pbr_neutral: return "pbr-neutral";
    case ToneMapper::aces: return "aces";
    case ToneMapper::linear: return "linear";
    }
    return "?";
}

glm::vec3 tone_map(const glm::vec3& linear, ToneMapper mapper, float exposure_stops) {
    glm::vec3 c = glm::max(linear * std::exp2(exposure_stops), glm::vec3(0.0f));
    switch (mapper) {
    case ToneMapper::linear: return glm::min(c, glm::vec3(1.0f));
    case ToneMapper::aces: {
        // Narkowicz 2015 fit of the ACES filmic curve.
        const float a = 2.51f, b = 0.03f, cc = 2.43f, d = 0.59f, e = 0.14f;
        return glm::clamp((c * (a * c + b)) / (c * (cc * c + d) + e), 0.0f, 1.0f);
    }
    case ToneMapper::pbr_neutral: {
        // Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024 reference implementation).
        const float start_compression = 0.8f - 0.04f, desaturation = 0.15f;
        float x = std::min(c.r, std::min(c.g, c.b));
        float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
        c -= offset;
        float peak = std::max(c.r, std::max(c.g, c.b));
        if (peak < start_compression) return glm::clamp(c, 0.0f, 1.0f);
        const float d = 1.0f - start_compression;
        float new_peak = 1.0f - d * d / (peak + d - start_compression);
        c *= new_peak / peak;
        float g = 1.0f - 1.0f / (desaturation * (peak - new_peak) + 1.0f);
        return glm::clamp(glm::mix(c, glm::vec3(new_peak), g), 0.0f, 1.0f);
    }
    }
    return c;
}

float srgb_encode(float l) {
    l = std::clamp(l, 0.0f, 1.0f);
    return l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
}

static std::string lower_extension(const std::string& path) {
    auto dot = path.find_last_of('.');
    auto slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    return ext;
}

ImageFormat image_format_from_path(const std::string& path) {
    std::string ext = lower_extension(path);
    if (ext == ".exr") return ImageFormat::exr;
    if (ext == ".pfm") return ImageFormat::pfm;
    if (ext == ".png") return ImageFormat::png;
    throw Error(path + ": unsupported image extension '" + ext + "' (expected .exr, .pfm or .png)");
}

namespace {

/// A temporary path next to the destination, unique to this process and call.
std::string temp_path_for(const std::string& path) {
    static int counter = 0;
    return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

void commit_temp(const std::string& tmp, const std::string& path) {
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw Error(path + ": cannot write (rename failed: " + std::strerror(errno) + ")");
    }
}

void check_image(const std::string& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3 * image.pixel_count())
        throw Error(path + ": refusing to write an empty or malformed image");
}

void write_exr(const std::string& tmp, const std::string& path, const Image& image) {
    const size_t n = image.pixel_count();
    // EXR stores channels in alphabetical order: B, G, R.
    std::vector<float> b(n), g(n), r(n);
    for (size_t i = 0; i < n; ++i) r[i] = image.rgb[3 * i], g[i] = image.rgb[3 * i + 1], b[i] = image.rgb[3 * i + 2];
    float* planes[3] = {b.data(), g.data(), r.data()};

    EXRHeader header;
    InitEXRHeader(&header);
    EXRImage exr;
    InitEXRImage(&exr);
    exr.num_channels = 3;
    exr.images = reinterpret_cast<unsigned char**>(planes);
    exr.width = image.width;
    exr.height = image.height;

    std::vector<EXRChannelInfo> channels(3);
    const char* names[3] = {"B", "G", "R"};
    for (int c = 0; c < 3; ++c) {
        std::memset(&channels[size_t(c)], 0, sizeof(EXRChannelInfo));
        std::snprintf(channels[size_t(c)].name, sizeof(channels[size_t(c)].name), "%s", names[c]);
    }
    int pixel_types[3] = {TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT};
    header.num_channels = 3;
    header.channels = channels.data();
    header.pixel_types = pixel_types;
    header.requested_pixel_types = pixel_types;
    header.compression_type = TINYEXR_COMPRESSIONTYPE_ZIP;

    std::vector<EXRAttribute> attributes;
    std::vector<std::string> values;
    values.reserve(image.metadata.size());
    for (const auto& [key, value] : image.metadata) {
        EXRAttribute a;
        std::memset(&a, 0, sizeof(a));
        std::snprintf(a.name, sizeof(a.name), "%s", key.c_str());
        std::snprintf(a.type, sizeof(a.type), "string");
        values.push_back(value);
        a.value = reinterpret_cast<unsigned char*>(values.back().data());
        a.size = int(values.back().size());
        attributes.push_back(a);
    }
    header.num_custom_attributes = int(attributes.size());
    header.custom_attributes = attributes.empty() ? nullptr : attributes.data();

    const char* err = nullptr;
    int rc = SaveEXRImageToFile(&exr, &header, tmp.c_str(), &err);
    if (rc != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "unknown error";
        if (err) FreeEXRErrorMessage(err);
        std::remove(tmp.c_str());
        throw Error(path + ": cannot write EXR: " + msg);
    }
}

void write_pfm(const std::string& tmp, const std::string& path, const Image& image) {
    std::ostringstream out;
    out << "PF\n" << image.width << " " << image.height << "\n-1.0\n";  // negative scale: little endian
    std::string bytes = out.str();
    // PFM rows go from the bottom row up.
    for (int y = image.height - 1; y >= 0; --y)
        bytes.append(reinterpret_cast<const char*>(&image.rgb[3 * size_t(y) * size_t(image.width)]),
                     sizeof(float) * 3 * size_t(image.width));
    std::ofstream f(tmp, std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    f.close();
    if (!f) {
        std::remove(tmp.c_str());
        throw Error(path + ": cannot write PFM");
    }
}

void write_png(const std::string& tmp, const std::string& path, const Image& image, ToneMapper mapper,
               float exposure) {
    std::vector<unsigned char> px(3 * image.pixel_count());
    for (size_t i = 0; i < image.pixel_count(); ++i) {
        glm::vec3 c(image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]);
        glm::vec3 t = tone_map(c, mapper, exposure);
        for (int k = 0; k < 3; ++k) px[3 * i + size_t(k)] = (unsigned char)std::lround(255.0f * srgb_encode(t[k]));
    }
    if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, px.data(), 3 * image.width)) {
        std::remove(tmp.c_str());
        throw Error(path + ": cannot write PNG");
    }
}

Image read_exr(const std::string& path) {
    EXRVersion version;
    if (ParseEXRVersionFromFile(&version, path.c_str()) != TINYEXR_SUCCESS)
        throw Error(path + ": not a readable OpenEXR file");
    if (version.multipart || version.non_image) throw Error(path + ": multipart/deep EXR is not supported");
    EXRHeader header;
    InitEXRHeader(&header);
    const char* err = nullptr;
    if (ParseEXRHeaderFromFile(&header, &version, path.c_str(), &err) != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "bad header";
        if (err) FreeEXRErrorMessage(err);
        throw Error(path + ": " + msg);
    }
    for (int c = 0; c < header.num_channels; ++c)
        if (header.pixel_types[c] == TINYEXR_PIXELTYPE_HALF) header.requested_pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;
    EXRImage exr;
    InitEXRImage(&exr);
    if (LoadEXRImageFromFile(&exr, &header, path.c_str(), &err) != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "bad image data";
        if (err) FreeEXRErrorMessage(err);
        FreeEXRHeader(&header);
        throw Error(path + ": " + msg);
    }
    Image image(exr.width, exr.height);
    int idx[3] = {-1, -1, -1};
    int y_channel = -1;
    for (int c = 0; c < header.num_channels; ++c) {
        std::string name = header.channels[c].name;
        if (name == "R") idx[0] = c;
        if (name == "G") idx[1] = c;
        if (name == "B") idx[2] = c;
        if (name == "Y") y_channel = c;
    }
    bool ok = exr.images != nullptr && ((idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0) || y_channel >= 0);
    for (int c = 0; ok && c < header.num_channels; ++c)
        if (header.requested_pixel_types[c] != TINYEXR_PIXELTYPE_FLOAT &&
            (c == idx[0] || c == idx[1] || c == idx[2] || c == y_channel))
            ok = false;
    if (ok) {
        for (size_t i = 0; i < image.pixel_count(); ++i)
            for (int k = 0; k < 3; ++k) {
                int ch = idx[0] >= 0 ? idx[k] : y_channel;
                image.rgb[3 * i + size_t(k)] = reinterpret_cast<const float*>(exr.images[ch])[i];
            }
        for (int a = 0; a < header.num_custom_attributes; ++a) {
            const EXRAttribute& at = header.custom_attributes[a];
            if (std::string(at.type) == "string" && at.value)
                image.metadata[at.name] = std::string(reinterpret_cast<const char*>(at.value), size_t(at.size));
        }
    }
    FreeEXRImage(&exr);
    FreeEXRHeader(&header);
    if (!ok) throw Error(path + ": EXR needs float R, G, B (or Y) channels in scanline format");
    return image;
}

Image read_pfm(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(path + ": cannot open");
    std::string magic;
    long w = 0, h = 0;
    double scale = 0;
    f >> magic >> w >> h >> scale;
    f.get();
    if (!f || (magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || w > 65536 || h > 65536 || scale == 0)
        throw Error(path + ": not a valid PFM header");
    const int channels = magic == "PF" ? 3 : 1;
    std::vector<float> data(size_t(w) * size_t(h) * size_t(channels));
    f.read(reinterpret_cast<char*>(data.data()), std::streamsize(data.size() * sizeof(float)));
    if (f.gcount() != std::streamsize(data.size() * sizeof(float))) throw Error(path + ": truncated PFM data");
    if (scale > 0) {  // big endian
        for (float& v : data) {
            uint32_t u;
            std::memcpy(&u, &v, 4);
            u = __builtin_bswap32(u);
            std::memcpy(&v, &u, 4);
        }
    }
    Image image{int(w), int(h)};
    for (long y = 0; y < h; ++y)
        for (long x = 0; x < w; ++x)
            for (int k = 0; k < 3; ++k) {
                size_t src = (size_t(h - 1 - y) * size_t(w) + size_t(x)) * size_t(channels) + size_t(channels == 3 ? k : 0);
                image.rgb[3 * (size_t(y) * size_t(w) + size_t(x)) + size_t(k)] = data[src];
            }
    return image;
}

Image read_png(const std::string& path) {
    int w = 0, h = 0, n = 0;
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(path + ": cannot open");
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (bytes.size() > (size_t(1) << 30)) throw Error(path + ": file too large");
    std::unique_ptr<unsigned char, void (*)(void*)> px(
        stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()), int(bytes.size()), &w, &h, &n, 3),
        stbi_image_free);
    if (!px) throw Error(path + ": not a readable PNG (" + std::string(stbi_failure_reason()) + ")");
    Image image(w, h);
    for (size_t i = 0; i < 3 * image.pixel_count(); ++i) image.rgb[i] = float(px.get()[i]) / 255.0f;
    return image;
}

} // namespace

void write_file_atomic(const std::string& path, const std::string& bytes) {
    std::string tmp = temp_path_for(path);
    {
        std::ofstream f(tmp, std::ios::binary);
        f.write(bytes.data(), std::streamsize(bytes.size()));
        f.close();
        if (!f) {
            std::remove(tmp.c_str());
            throw Error(path + ": cannot write (" + std::strerror(errno) + ")");
        }
    }
    commit_temp(tmp, path);
}

void write_png8(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
    if (width <= 0 || height <= 0 || rgb.size() != size_t(3) * size_t(width) * size_t(height))
        throw Error(path + ": refusing to write an empty or malformed image");
    std::string tmp = temp_path_for(path);
    if (!stbi_write_png(tmp.c_str(), width, height, 3, rgb.data(), 3 * width)) {
        std::remove(tmp.c_str());
        throw Error(path + ": cannot write PNG");
    }
    commit_temp(tmp, path);
}

void write_image(const std::string& path, const Image& image, ToneMapper mapper, float exposure_stops) {
    ImageFormat format = image_format_from_path(path);
    check_image(path, image);
    std::string tmp = temp_path_for(path);
    switch (format) {
    case ImageFormat::exr: write_exr(tmp, path, image); break;
    case ImageFormat::pfm: write_pfm(tmp, path, image); break;
    case ImageFormat::png: write_png(tmp, path, image, mapper, exposure_stops); break;
    }
    commit_temp(tmp, path);
}

Image read_image(const std::string& path) {
    switch (image_format_from_path(path)) {
    case ImageFormat::exr: return read_exr(path);
    case ImageFormat::pfm: return read_pfm(path);
    case ImageFormat::png: return read_png(path);
    }
    throw Error(path + ": unsupported image format");
}

} // namespace snell
