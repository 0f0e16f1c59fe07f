// A linear RGB float image with string metadata, and its file formats (EXR float, PFM, tone-mapped PNG).
//
// Pixel (x, y) has y counted from the top row, matching the camera's film convention (camera.h).
#pragma once

#include <glm/glm.hpp>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace snell {

/// Linear RGB, 3 floats per pixel, row-major from the top row.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;                       ///< size 3·width·height
    std::map<std::string, std::string> metadata;  ///< written as EXR string attributes

    Image() = default;
    Image(int w, int h, float fill = 0.0f) : width(w), height(h), rgb(size_t(3) * size_t(w) * size_t(h), fill) {}

    size_t pixel_count() const { return size_t(width) * size_t(height); }
    glm::vec3 at(int x, int y) const {
        const float* p = &rgb[3 * (size_t(y) * size_t(width) + size_t(x))];
        return {p[0], p[1], p[2]};
    }
    void set(int x, int y, const glm::vec3& v) {
        float* p = &rgb[3 * (size_t(y) * size_t(width) + size_t(x))];
        p[0] = v.x, p[1] = v.y, p[2] = v.z;
    }
    /// Mean of each channel over all pixels (in double).
    glm::dvec3 mean() const;
};

/// Tone mappers for display outputs; the GLSL twin lives in shaders/lib/tonemap.glsl.
enum class ToneMapper { pbr_neutral, aces, linear };

/// Parses "pbr-neutral" | "aces" | "linear"; throws snell::Error otherwise.
ToneMapper parse_tone_mapper(const std::string& name);
const char* tone_mapper_name(ToneMapper t);

/// Maps linear radiance times 2^exposure to display-referred [0,1] (before the sRGB transfer function).
glm::vec3 tone_map(const glm::vec3& linear, ToneMapper mapper, float exposure_stops);

/// sRGB opto-electronic transfer function for one channel in [0,1].
float srgb_encode(float linear);

/// File format chosen from the extension: ".exr" | ".pfm" | ".png"; throws snell::Error for others.
enum class ImageFormat { exr, pfm, png };
ImageFormat image_format_from_path(const std::string& path);

/// Writes `image` to `path` atomically (a temporary file in the same folder, then rename), so a failed or
/// interrupted write never damages an existing good file. PNG is tone-mapped with `mapper` and `exposure`;
/// EXR stores float RGB and every metadata entry as a string attribute; PFM stores float RGB.
/// Throws snell::Error naming the file on any failure.
void write_image(const std::string& path, const Image& image, ToneMapper mapper = ToneMapper::pbr_neutral,
                 float exposure_stops = 0.0f);

/// Bounds on the files read_image accepts, checked against the header before any pixel memory is allocated,
/// so a corrupt or hostile header (a 10-byte file that claims 10⁶ × 10⁶ pixels) costs nothing.
struct ImageReadLimits {
    /// Widest and tallest image: 16384 is the largest `snell render --size` writes, so every image snell
    /// writes can be read back.
    int max_side = 16384;
    /// Most pixels: a full 16384² image (3 GiB as float RGB, the largest a render can produce).
    size_t max_pixels = size_t(16384) * size_t(16384);
    /// Largest file read into memory: a 16384² uncompressed float RGBA EXR (4 GiB) plus room for its header
    /// and offset table; anything larger cannot be an image within the limits above.
    size_t max_file_bytes = (size_t(4) << 30) + (size_t(64) << 20);
};

/// Reads an EXR (RGB or RGBA or Y; string attributes into metadata), PFM (colour or greyscale) or PNG
/// (8-bit values divided by 255, not linearised). Throws snell::Error, one line naming the file, for an
/// unreadable, empty, truncated, corrupt or over-limit file; never crashes or allocates for a header's claim
/// beyond `limits`.
Image read_image(const std::string& path, const ImageReadLimits& limits = {});

/// The same readers over bytes in memory (the fuzz targets' entry); `name` stands for the file in errors.
Image read_image_from_memory(const unsigned char* data, size_t size, ImageFormat format, const std::string& name,
                             const ImageReadLimits& limits = {});

/// Writes 8-bit RGB pixels (3 bytes each, top row first) as a PNG, atomically (the viewer's screenshots).
void write_png8(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb);

/// Writes `bytes` to `path` atomically (temporary file + rename). Throws snell::Error naming the file.
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace snell
