// Image files: EXR/PFM round trips with metadata, PNG tone mapping, atomic writes, clear errors on bad files.
#include "core/error.h"
#include "core/image.h"
#include "tests/support/gltf_writer.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace snell {

namespace {

Image gradient(int w, int h) {
    Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.set(x, y, {x * 0.1f, y * 0.25f, (x + 1) * (y + 2) * 0.01f});
    return img;
}

std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(ImageIo, ExrRoundTripKeepsPixelsAndMetadata) {
    std::string dir = test::make_temp_dir("exr");
    Image img = gradient(7, 5);
    img.metadata["spp"] = "64";
    img.metadata["method"] = "walter";
    write_image(dir + "/a.exr", img);
    Image back = read_image(dir + "/a.exr");
    ASSERT_EQ(back.width, 7);
    ASSERT_EQ(back.height, 5);
    for (size_t i = 0; i < img.rgb.size(); ++i) EXPECT_EQ(back.rgb[i], img.rgb[i]);  // float storage is exact
    EXPECT_EQ(back.metadata["spp"], "64");
    EXPECT_EQ(back.metadata["method"], "walter");
}

TEST(ImageIo, PfmRoundTripIsExactAndTopRowFirst) {
    std::string dir = test::make_temp_dir("pfm");
    Image img = gradient(4, 3);
    write_image(dir + "/a.pfm", img);
    Image back = read_image(dir + "/a.pfm");
    ASSERT_EQ(back.width, 4);
    ASSERT_EQ(back.height, 3);
    EXPECT_EQ(back.rgb, img.rgb);
    // PFM stores the bottom row first: the first float after the header is pixel (0, 2).
    std::string bytes = slurp(dir + "/a.pfm");
    float first;
    std::memcpy(&first, bytes.data() + std::string("PF\n4 3\n-1.0\n").size(), 4);
    EXPECT_EQ(first, img.at(0, 2).x);
}

TEST(ImageIo, PngIsToneMappedSrgb) {
    std::string dir = test::make_temp_dir("png");
    Image img(2, 1);
    img.set(0, 0, {0.0f, 0.0f, 0.0f});
    img.set(1, 0, {0.5f, 0.5f, 0.5f});
    write_image(dir + "/a.png", img, ToneMapper::linear, 0.0f);
    Image back = read_image(dir + "/a.png");
    EXPECT_EQ(back.at(0, 0).x, 0.0f);
    EXPECT_NEAR(back.at(1, 0).x, srgb_encode(0.5f), 1.0f / 255.0f);
}

TEST(ImageIo, ToneMappersAreMonotoneAndBounded) {
    for (ToneMapper t : {ToneMapper::pbr_neutral, ToneMapper::aces, ToneMapper::linear}) {
        float previous = -1;
        for (float v = 0; v < 20; v += 0.05f) {
            float m = tone_map(glm::vec3(v), t, 0.0f).x;
            EXPECT_GE(m, previous - 1e-6f) << tone_mapper_name(t);
            EXPECT_LE(m, 1.0f);
            previous = m;
        }
    }
    EXPECT_EQ(parse_tone_mapper("aces"), ToneMapper::aces);
    EXPECT_THROW(parse_tone_mapper("reinhard"), Error);
}

TEST(ImageIo, FailedWriteNeverDamagesAnExistingFile) {
    std::string dir = test::make_temp_dir("atomic");
    std::string path = dir + "/good.exr";
    write_image(path, gradient(3, 3));
    std::string before = slurp(path);
    Image broken;  // empty: refused before anything is written
    EXPECT_THROW(write_image(path, broken), Error);
    EXPECT_EQ(slurp(path), before);
    // No temporary files are left behind.
    int files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
    EXPECT_EQ(files, 1);
    EXPECT_THROW(write_image(dir + "/missing-folder/x.exr", gradient(2, 2)), Error);
    EXPECT_THROW(write_image(dir + "/x.bmp", gradient(2, 2)), Error);
}

TEST(ImageIo, BadFilesGiveErrorsNamingThem) {
    std::string dir = test::make_temp_dir("bad");
    for (const char* name : {"junk.exr", "junk.pfm", "junk.png"}) {
        std::ofstream(dir + "/" + name) << "definitely not an image";
        try {
            read_image(dir + "/" + name);
            FAIL() << name << " was accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
    }
    std::ofstream(dir + "/short.pfm") << "PF\n4 4\n-1.0\n1234";
    EXPECT_THROW(read_image(dir + "/short.pfm"), Error);
    EXPECT_THROW(read_image(dir + "/absent.exr"), Error);
}

namespace {

/// Writes `bytes` to dir/name and returns the path.
std::string put(const std::string& dir, const std::string& name, const std::string& bytes) {
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
    return dir + "/" + name;
}

/// read_image must refuse `path` with one line naming it (and, when given, containing `says`).
void expect_refused(const std::string& path, const std::string& says = "") {
    try {
        Image img = read_image(path);
        ADD_FAILURE() << path << " was accepted as " << img.width << "x" << img.height;
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path, 0), 0u) << what;  // the message starts with the file's name
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        if (!says.empty()) {
            EXPECT_NE(what.find(says), std::string::npos) << what;
        }
    }
}

void put_u32(std::string& bytes, size_t at, uint32_t v, bool big_endian) {
    for (int i = 0; i < 4; ++i)
        bytes[at + size_t(i)] = char(big_endian ? (v >> (24 - 8 * i)) & 0xff : (v >> (8 * i)) & 0xff);
}

/// Every malformed variant of a valid `good` file of `ext`: empty, truncated at several lengths, and with
/// bytes after the header overwritten (each must be refused or, for a corrupt pixel, read at the right size).
void expect_malformed_variants_refused(const std::string& dir, const std::string& ext, const std::string& good,
                                       size_t header_bytes) {
    expect_refused(put(dir, "empty" + ext, ""));
    for (size_t cut : {size_t(1), size_t(7), header_bytes / 2, header_bytes, good.size() / 2, good.size() - 1})
        expect_refused(put(dir, "cut" + std::to_string(cut) + ext, good.substr(0, cut)));
    // Corrupt: each byte of the header in turn set to 0xff, then the data region zeroed; a variant that still
    // decodes must have the header's size (a flipped pixel is still a valid image).
    for (size_t i = 0; i < good.size(); ++i) {
        std::string bad = good;
        if (i < header_bytes) bad[i] = char(0xff);
        else std::fill(bad.begin() + std::ptrdiff_t(i), bad.end(), '\0');
        std::string path = put(dir, "corrupt" + ext, bad);
        try {
            Image img = read_image(path);
            EXPECT_EQ(img.rgb.size(), 3 * img.pixel_count());
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
        if (i >= header_bytes) break;
    }
}

}  // namespace

TEST(ImageIo, MalformedPfmIsRefusedOnOneLine) {
    std::string dir = test::make_temp_dir("bad-pfm");
    write_image(dir + "/good.pfm", gradient(5, 4));
    std::string good = slurp(dir + "/good.pfm");
    expect_malformed_variants_refused(dir, ".pfm", good, std::string("PF\n5 4\n-1.0\n").size());
    // Absurd dimensions: refused from the header (under ASan an attempt to allocate 12 TB would abort).
    expect_refused(put(dir, "huge.pfm", "PF\n1000000 1000000\n-1.0\n" + std::string(64, '\0')),
                   "claims 1000000x1000000");
    expect_refused(put(dir, "overflow.pfm", "PF\n99999999999999999999 2\n-1.0\n1234"), "claims");
    expect_refused(put(dir, "negative.pfm", "PF\n-4 4\n-1.0\n1234"), "claims -4x4");
    // Within the limits but truncated: refused before the 3 GiB of pixels are allocated.
    expect_refused(put(dir, "big.pfm", "PF\n16384 16384\n-1.0\n" + std::string(64, '\0')), "truncated PFM data");
    expect_refused(put(dir, "scale.pfm", "PF\n1 1\n0\n" + std::string(12, '\0')), "not a valid PFM header");
    expect_refused(put(dir, "magic.pfm", "P6\n1 1\n-1\n" + std::string(12, '\0')), "not a valid PFM header");
}

TEST(ImageIo, MalformedPngIsRefusedOnOneLine) {
    std::string dir = test::make_temp_dir("bad-png");
    write_image(dir + "/good.png", gradient(6, 5));
    std::string good = slurp(dir + "/good.png");
    const size_t ihdr_end = 8 + 8 + 13 + 4;  // signature, IHDR length and type, 13 bytes of fields, CRC
    expect_malformed_variants_refused(dir, ".png", good, ihdr_end);
    // IHDR's width and height (big endian, after the signature and the chunk's length and type).
    std::string huge = good;
    put_u32(huge, 16, 1000000, true), put_u32(huge, 20, 1000000, true);
    expect_refused(put(dir, "huge.png", huge), "claims 1000000x1000000");
    std::string big = good;
    put_u32(big, 16, 16384, true), put_u32(big, 20, 16384, true);
    expect_refused(put(dir, "big.png", big), "truncated PNG");
    expect_refused(put(dir, "jpeg.png", "\xff\xd8\xff\xe0" + std::string(64, '\0')), "bad signature");
}

TEST(ImageIo, MalformedExrIsRefusedOnOneLine) {
    std::string dir = test::make_temp_dir("bad-exr");
    Image img = gradient(7, 6);
    img.metadata["spp"] = "16";
    write_image(dir + "/good.exr", img);
    std::string good = slurp(dir + "/good.exr");
    const std::string window = std::string("dataWindow") + '\0' + "box2i" + '\0';
    const size_t at = good.find(window);
    ASSERT_NE(at, std::string::npos);
    const size_t box = at + window.size() + 4;  // min_x, min_y, max_x, max_y after the attribute's size
    expect_malformed_variants_refused(dir, ".exr", good, box + 16);
    std::string huge = good;
    put_u32(huge, box + 8, 999999, false), put_u32(huge, box + 12, 999999, false);
    expect_refused(put(dir, "huge.exr", huge), "claims 1000000x1000000");
    // min = INT_MIN, max = INT_MAX: 2^32 columns, which tinyexr's int arithmetic would wrap.
    std::string wrap = good;
    put_u32(wrap, box, 0x80000000u, false), put_u32(wrap, box + 8, 0x7fffffffu, false);
    expect_refused(put(dir, "wrap.exr", wrap), "claims 4294967296x6");
    // Within the limits, but a few hundred bytes cannot hold 16384² pixels even at ZIP's best ratio.
    std::string big = good;
    put_u32(big, box + 8, 16383, false), put_u32(big, box + 12, 16383, false);
    expect_refused(put(dir, "big.exr", big), "truncated EXR data");
    // A "type" attribute tinyexr does not know (or a tiled type in a scanline file) made Debian's tinyexr assert and
    // abort the process (fuzz_image_exr found three: a bad value, one behind an empty "type" that tinyexr skips, and
    // one followed by a good "type" after an attribute tinyexr fails on — it converts what it read even then):
    // refused on one line before tinyexr parses the header. The fuzzer's inputs are kept as
    // regressions, and the same refusal is checked on a well-formed file.
    for (const char* f :
         {"regression-type-attribute-tinyexr-assert.exr", "regression-second-type-attribute-tinyexr-assert.exr",
          "regression-type-before-failed-attribute-tinyexr-assert.exr"})
        expect_refused(std::string(SNELL_SOURCE_DIR) + "/tests/fuzz/corpus/exr/" + f, "is not a scanline image");
    const std::string name_attr = std::string("type") + '\0' + "string" + '\0';
    std::string tiled = good;
    const std::string attr = name_attr + std::string("\x0a\0\0\0", 4) + "tiledimage";
    tiled.insert(8, attr);  // first attribute after the magic and version
    expect_refused(put(dir, "tiledtype.exr", tiled), "'tiledimage' is not a scanline image");
}

TEST(ImageIo, LimitsAreCheckedBeforeDecoding) {
    std::string dir = test::make_temp_dir("limits");
    for (const char* ext : {".exr", ".pfm", ".png"}) {
        std::string path = dir + "/a" + ext;
        write_image(path, gradient(40, 30));
        ImageReadLimits limits;
        EXPECT_EQ(read_image(path, limits).width, 40) << ext;
        limits.max_side = 39;
        EXPECT_THROW(read_image(path, limits), Error) << ext;
        limits = ImageReadLimits{};
        limits.max_pixels = 40 * 30 - 1;
        EXPECT_THROW(read_image(path, limits), Error) << ext;
        limits = ImageReadLimits{};
        limits.max_file_bytes = 10;
        EXPECT_THROW(read_image(path, limits), Error) << ext;
    }
    EXPECT_THROW(read_image(dir), Error);  // a folder named like no image
    std::filesystem::create_directory(dir + "/folder.exr");
    expect_refused(dir + "/folder.exr");
}

}  // namespace snell
