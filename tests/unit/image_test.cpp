// Image files: EXR/PFM round trips with metadata, PNG tone mapping, atomic writes, clear errors on bad files.
#include "core/error.h"
#include "core/image.h"
#include "tests/support/gltf_writer.h"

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

} // namespace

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

} // namespace snell
