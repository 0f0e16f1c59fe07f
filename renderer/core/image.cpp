// Image file formats: EXR through tinyexr, PFM by hand, PNG through stb_image; all writes atomic, all reads
// bounded by ImageReadLimits before anything is allocated for a header's claim.
#include "core/image.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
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

void write_png(const std::string& tmp, const std::string& path, const Image& image, ToneMapper mapper, float exposure) {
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

/// `message` on one line: tinyexr's messages end in newlines and may hold several, stb_image's quote a chunk's
/// raw type bytes; the command line promises one line naming the file.
std::string one_line(std::string message) {
    for (char& ch : message)
        if ((unsigned char)ch < 0x20 || ch == 0x7f) ch = ' ';
    while (!message.empty() && message.back() == ' ') message.pop_back();
    return message;
}

/// Refuses a header's dimensions outside `limits` (before anything is allocated for them).
void check_dimensions(const std::string& name, const char* format, long long w, long long h,
                      const ImageReadLimits& limits) {
    const bool ok =
        w >= 1 && h >= 1 && w <= limits.max_side && h <= limits.max_side && size_t(w) * size_t(h) <= limits.max_pixels;
    if (!ok)
        throw Error(name + ": " + format + " header claims " + std::to_string(w) + "x" + std::to_string(h) +
                    " pixels (read: 1 to " + std::to_string(limits.max_side) + " per side, at most " +
                    std::to_string(limits.max_pixels) + " pixels)");
}

/// Frees a parsed EXR header (or image) on every path out of read_exr.
struct ExrHeaderOwner {
    EXRHeader* header;
    ~ExrHeaderOwner() { FreeEXRHeader(header); }
};
struct ExrImageOwner {
    EXRImage* image;
    ~ExrImageOwner() { FreeEXRImage(image); }
};

/// The first "type" attribute value of the EXR header (up to its first NUL, as tinyexr reads it) that is not
/// "scanlineimage", or "" when there is none. Debian's tinyexr 1.0.1 asserts — aborts the process — on a "type"
/// other than the four it knows or one that contradicts the tiled flag (ConvertHeader, which it calls even after
/// the header failed to parse, with whatever it had read; fuzz_image_exr found three such inputs). So every
/// attribute the walk can reach counts, not just the last: refusing a file tinyexr would have refused anyway costs
/// nothing, and a file it parses has exactly this attribute list.
std::string exr_bad_part_type(const unsigned char* data, size_t size) {
    size_t at = 8;  // magic and version
    while (at < size && data[at] != 0) {
        auto cstr = [&](std::string& out) {
            size_t len = strnlen(reinterpret_cast<const char*>(data + at), size - at);
            if (len == size - at) return false;
            out.assign(reinterpret_cast<const char*>(data + at), len);
            at += len + 1;
            return true;
        };
        std::string attr, type;
        if (!cstr(attr) || !cstr(type) || size - at < 4) return "";
        uint32_t len = uint32_t(data[at]) | uint32_t(data[at + 1]) << 8 | uint32_t(data[at + 2]) << 16 |
                       uint32_t(data[at + 3]) << 24;
        at += 4;
        if (len > size - at) return "";
        if (attr == "type" && len > 0 && data[at] != 0) {  // tinyexr skips an empty value
            std::string value(reinterpret_cast<const char*>(data + at),
                              strnlen(reinterpret_cast<const char*>(data + at), len));
            if (value != "scanlineimage") return value;
        }
        at += len;
    }
    return "";
}

Image read_exr(const unsigned char* data, size_t size, const std::string& name, const ImageReadLimits& limits) {
    EXRVersion version;
    if (ParseEXRVersionFromMemory(&version, data, size) != TINYEXR_SUCCESS)
        throw Error(name + ": not a readable OpenEXR file");
    if (version.multipart || version.non_image) throw Error(name + ": multipart/deep EXR is not supported");
    const char* k_layout = ": EXR needs float R, G, B (or Y) channels in scanline format";
    if (version.tiled) throw Error(name + k_layout);
    if (std::string type = exr_bad_part_type(data, size); !type.empty())
        throw Error(name + ": EXR part type '" + one_line(type) + "' is not a scanline image");
    EXRHeader header;
    InitEXRHeader(&header);
    const char* err = nullptr;
    // tinyexr fills the header's arrays even when parsing fails: it is freed on every path.
    ExrHeaderOwner header_owner{&header};
    if (ParseEXRHeaderFromMemory(&header, &version, data, size, &err) != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "bad header";
        if (err) FreeEXRErrorMessage(err);
        throw Error(name + ": " + one_line(msg));
    }
    if (header.tiled) throw Error(name + k_layout);
    // The data window's size in 64 bits: a corrupt header's min/max overflow tinyexr's int arithmetic.
    const EXRBox2i& dw = header.data_window;
    const long long w = (long long)dw.max_x - dw.min_x + 1, h = (long long)dw.max_y - dw.min_y + 1;
    check_dimensions(name, "EXR", w, h, limits);
    // tinyexr allocates a plane per channel: bound the channels too (RGBA's 4 planes per pixel of the limit).
    const size_t pixels = size_t(w) * size_t(h);
    if (header.num_channels < 1 || size_t(header.num_channels) * pixels > 4 * limits.max_pixels)
        throw Error(name + ": EXR header claims " + std::to_string(header.num_channels) + " channels of " +
                    std::to_string(w) + "x" + std::to_string(h) + " pixels (more than 4 planes at the pixel limit)");
    size_t bytes_per_pixel = 0;
    for (int c = 0; c < header.num_channels; ++c) {
        bytes_per_pixel += header.pixel_types[c] == TINYEXR_PIXELTYPE_HALF ? 2 : 4;
        if (header.channels[c].x_sampling != 1 || header.channels[c].y_sampling != 1)
            throw Error(name + ": subsampled EXR channels are not supported");
    }
    // tinyexr allocates every plane before it decodes a chunk, so a header's claim is checked against what the
    // file can hold first. Uncompressed, the pixels are stored as they are. Compressed, none of tinyexr's
    // codecs expands more than 2048:1: RLE 64:1 (2 bytes per run of 128), ZIP/ZIPS 1032:1 (deflate's 258-byte
    // match per 2 bits), PXR24 1376:1 (deflate over 3 of every 4 bytes), PIZ about 455:1 (a 9-bit Huffman
    // run code per 256 values). A file too short for its pixels is truncated.
    const size_t k_max_expansion = 2048;
    const size_t expansion = header.compression_type == TINYEXR_COMPRESSIONTYPE_NONE ? 1 : k_max_expansion;
    if (size * expansion < pixels * bytes_per_pixel)
        throw Error(name + ": truncated EXR data (" + std::to_string(size) + " bytes cannot hold " + std::to_string(w) +
                    "x" + std::to_string(h) + " pixels of " + std::to_string(bytes_per_pixel) + " bytes)");
    // tinyexr sizes its chunk offset table by the header's chunkCount before it reads one: a claim of more 8-byte
    // offsets than the file holds bytes is refused (the EXR fuzzer's out-of-memory, 2026-12-25).
    if (header.chunk_count > 0 && size_t(header.chunk_count) > size / 8)
        throw Error(name + ": EXR header claims " + std::to_string(header.chunk_count) + " chunks, more than its " +
                    std::to_string(size) + " bytes can hold the offsets of");
    for (int c = 0; c < header.num_channels; ++c)
        if (header.pixel_types[c] == TINYEXR_PIXELTYPE_HALF) header.requested_pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;
    EXRImage exr;
    InitEXRImage(&exr);
    // tinyexr 1.0.1 frees a failed decode's planes by exr.num_channels, which it sets only on success (and it
    // leaves exr.images dangling): set the count first, and never free the image again after a failure.
    exr.num_channels = header.num_channels;
    if (LoadEXRImageFromMemory(&exr, &header, data, size, &err) != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "bad image data";
        if (err) FreeEXRErrorMessage(err);
        throw Error(name + ": " + one_line(msg));
    }
    ExrImageOwner image_owner{&exr};
    int idx[3] = {-1, -1, -1};
    int y_channel = -1;
    for (int c = 0; c < header.num_channels; ++c) {
        std::string channel = header.channels[c].name;
        if (channel == "R") idx[0] = c;
        if (channel == "G") idx[1] = c;
        if (channel == "B") idx[2] = c;
        if (channel == "Y") y_channel = c;
    }
    // R, G and B when all three exist, else Y (a file with R and Y but no B is read as grey, never indexed at -1).
    const bool rgb = idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0;
    if (!rgb) idx[0] = idx[1] = idx[2] = y_channel;
    bool ok = exr.images != nullptr && exr.width == w && exr.height == h && idx[0] >= 0;
    for (int c = 0; ok && c < header.num_channels; ++c)
        if (header.requested_pixel_types[c] != TINYEXR_PIXELTYPE_FLOAT &&
            (c == idx[0] || c == idx[1] || c == idx[2] || c == y_channel))
            ok = false;
    if (!ok) throw Error(name + k_layout);
    Image image{int(w), int(h)};
    for (size_t i = 0; i < image.pixel_count(); ++i)
        for (int k = 0; k < 3; ++k)
            image.rgb[3 * i + size_t(k)] = reinterpret_cast<const float*>(exr.images[idx[k]])[i];
    for (int a = 0; a < header.num_custom_attributes; ++a) {
        const EXRAttribute& at = header.custom_attributes[a];
        if (std::string(at.type) == "string" && at.value && at.size >= 0)
            image.metadata[at.name] = std::string(reinterpret_cast<const char*>(at.value), size_t(at.size));
    }
    return image;
}

/// Reads one whitespace-delimited PFM header token at `pos`; false when none, or when it is longer than any
/// sane header field (32 characters: the longest float a writer prints is 24).
bool pfm_token(const unsigned char* data, size_t size, size_t& pos, std::string& token) {
    while (pos < size && std::isspace(data[pos])) ++pos;
    token.clear();
    while (pos < size && !std::isspace(data[pos]) && token.size() <= 32) token += char(data[pos++]);
    return !token.empty() && token.size() <= 32;
}

Image read_pfm(const unsigned char* data, size_t size, const std::string& name, const ImageReadLimits& limits) {
    std::string magic, tw, th, ts;
    size_t pos = 0;
    bool ok = pfm_token(data, size, pos, magic) && (magic == "PF" || magic == "Pf") && pfm_token(data, size, pos, tw) &&
              pfm_token(data, size, pos, th) && pfm_token(data, size, pos, ts) && pos < size;
    char* end = nullptr;
    const long long w = ok ? std::strtoll(tw.c_str(), &end, 10) : 0;
    ok = ok && *end == '\0';
    const long long h = ok ? std::strtoll(th.c_str(), &end, 10) : 0;
    ok = ok && *end == '\0';
    const double scale = ok ? std::strtod(ts.c_str(), &end) : 0.0;
    ok = ok && *end == '\0' && std::isfinite(scale) && scale != 0;
    if (!ok) throw Error(name + ": not a valid PFM header");
    ++pos;  // the single whitespace byte between the header and the pixels
    check_dimensions(name, "PFM", w, h, limits);
    const size_t channels = magic == "PF" ? 3 : 1;
    const size_t need = size_t(w) * size_t(h) * channels * sizeof(float);
    if (size - pos < need)
        throw Error(name + ": truncated PFM data (" + std::to_string(need) + " bytes of pixels, the file has " +
                    std::to_string(size - pos) + ")");
    Image image{int(w), int(h)};
    for (long long y = 0; y < h; ++y)
        for (long long x = 0; x < w; ++x)
            for (size_t k = 0; k < 3; ++k) {
                // PFM rows go from the bottom row up; a positive scale means big-endian floats.
                size_t src = (size_t(h - 1 - y) * size_t(w) + size_t(x)) * channels + (channels == 3 ? k : 0);
                uint32_t u;
                std::memcpy(&u, data + pos + 4 * src, 4);
                if (scale > 0) u = __builtin_bswap32(u);
                std::memcpy(&image.rgb[3 * (size_t(y) * size_t(w) + size_t(x)) + k], &u, 4);
            }
    return image;
}

/// Walks the PNG's chunk framing up to IEND: a file cut short of its complete IEND chunk is truncated even when
/// its pixels happen to be whole (stb_image stops at IEND without reading its CRC). An IDAT of length 0 before
/// any pixel data is refused too: stb_image copies it from a null buffer (undefined behaviour UBSan reports).
void check_png_chunks(const unsigned char* data, size_t size, const std::string& name) {
    auto be32 = [&](size_t at) {
        return (uint32_t(data[at]) << 24) | (uint32_t(data[at + 1]) << 16) | (uint32_t(data[at + 2]) << 8) |
               data[at + 3];
    };
    bool seen_data = false;
    for (size_t pos = 8; size - pos >= 12;) {  // each chunk: length, type, data, CRC
        const size_t length = be32(pos);
        if (length > size - pos - 12) break;
        if (std::memcmp(data + pos + 4, "IEND", 4) == 0) return;
        if (std::memcmp(data + pos + 4, "IDAT", 4) == 0) {
            if (length == 0 && !seen_data) throw Error(name + ": corrupt PNG (an empty IDAT chunk before any pixels)");
            seen_data = true;
        }
        pos += 12 + length;
    }
    throw Error(name + ": truncated PNG (no complete IEND chunk)");
}

Image read_png(const unsigned char* data, size_t size, const std::string& name, const ImageReadLimits& limits) {
    static const unsigned char k_signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    if (size < 8 || std::memcmp(data, k_signature, 8) != 0) throw Error(name + ": not a PNG file (bad signature)");
    // stb_image takes an int length.
    if (size > size_t(std::numeric_limits<int>::max())) throw Error(name + ": file too large for a PNG");
    // The first chunk is IHDR (length 13): its big-endian width and height are checked here, before stb_image
    // (whose own refusals all read "unknown image type") allocates anything.
    if (size < 33 || std::memcmp(data + 8, "\0\0\0\x0dIHDR", 8) != 0)
        throw Error(name + ": not a readable PNG (no IHDR chunk first)");
    auto be32 = [&](size_t at) {
        return (uint32_t(data[at]) << 24) | (uint32_t(data[at + 1]) << 16) | (uint32_t(data[at + 2]) << 8) |
               data[at + 3];
    };
    const long long w = be32(16), h = be32(20);
    check_dimensions(name, "PNG", w, h, limits);
    // Deflate expands at most 1032:1 (a 258-byte match per 2 bits), and each row holds at least a filter byte
    // and one bit per pixel: a file too short for that is truncated, refused before stb_image allocates.
    const size_t raw_min = size_t(h) * (1 + (size_t(w) + 7) / 8);
    if (raw_min / 1032 > size)
        throw Error(name + ": truncated PNG (" + std::to_string(size) + " bytes cannot hold " + std::to_string(w) +
                    "x" + std::to_string(h) + " pixels)");
    check_png_chunks(data, size, name);
    int n = 0;
    int w2 = 0, h2 = 0;
    std::unique_ptr<unsigned char, void (*)(void*)> px(stbi_load_from_memory(data, int(size), &w2, &h2, &n, 3),
                                                       stbi_image_free);
    if (!px) throw Error(name + ": not a readable PNG (" + one_line(stbi_failure_reason()) + ")");
    if (w2 != w || h2 != h) throw Error(name + ": PNG size changed between its header and its pixels");
    Image image(w, h);
    for (size_t i = 0; i < 3 * image.pixel_count(); ++i) image.rgb[i] = float(px.get()[i]) / 255.0f;
    return image;
}

/// The whole file, refused when larger than `max_bytes` (checked from its size before reading).
std::string read_file_bounded(const std::string& path, size_t max_bytes) {
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) throw Error(path + ": cannot open");
    const std::streamoff size = f.tellg();
    if (size < 0) throw Error(path + ": cannot read");
    if (size_t(size) > max_bytes)
        throw Error(path + ": file too large (" + std::to_string(size) + " bytes, at most " +
                    std::to_string(max_bytes) + " are read)");
    std::string bytes(size_t(size), '\0');
    f.seekg(0);
    f.read(bytes.data(), size);
    if (!f || f.gcount() != size) throw Error(path + ": cannot read");
    return bytes;
}

}  // namespace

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

Image read_image_from_memory(const unsigned char* data, size_t size, ImageFormat format, const std::string& name,
                             const ImageReadLimits& limits) {
    try {
        switch (format) {
        case ImageFormat::exr: return read_exr(data, size, name, limits);
        case ImageFormat::pfm: return read_pfm(data, size, name, limits);
        case ImageFormat::png: return read_png(data, size, name, limits);
        }
    } catch (const std::bad_alloc&) {
        // Within the limits but beyond this machine's memory: still bad input for this run, named.
        throw Error(name + ": not enough memory to decode the image");
    }
    throw Error(name + ": unsupported image format");
}

Image read_image(const std::string& path, const ImageReadLimits& limits) {
    ImageFormat format = image_format_from_path(path);
    std::string bytes = read_file_bounded(path, limits.max_file_bytes);
    return read_image_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), format, path,
                                  limits);
}

}  // namespace snell
