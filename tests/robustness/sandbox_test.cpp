// The loader never reads outside the scene's folder: relative escapes, absolute paths, schemes, symlinks and
// the current directory (which tinygltf 2.7 searches by itself) are all refused with a one-line error.
#include "core/error.h"
#include "scene/gltf_loader.h"
#include "tests/support/gltf_writer.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

namespace snell {

namespace fs = std::filesystem;

namespace {

/// Writes the glass-box scene with an external buffer `uri` into dir/scene/, with the real .bin at `bin_path`.
std::string scene_with_buffer(const std::string& dir, const std::string& uri, const std::string& bin_path) {
    test::TestScene sc = test::glass_box_scene();
    std::vector<uint8_t> bin;
    sc.buffer_uri = uri;
    std::string json = test::to_gltf_json(sc, &bin);
    fs::create_directories(dir + "/scene");
    fs::create_directories(fs::path(bin_path).parent_path());
    std::ofstream(bin_path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
    std::string path = dir + "/scene/scene.gltf";
    std::ofstream(path) << json;
    return path;
}

void expect_refused(const std::string& path, const std::string& part) {
    try {
        load_scene(path);
        ADD_FAILURE() << "loaded " << path;
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find(part), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind(path, 0), 0u) << m;
    }
}

}  // namespace

TEST(Sandbox, BufferInsideTheFolderLoads) {
    std::string dir = test::make_temp_dir("sandbox-ok");
    std::string path = scene_with_buffer(dir, "data/box.bin", dir + "/scene/data/box.bin");
    EXPECT_EQ(load_scene(path).triangle_count(), 12u);
}

TEST(Sandbox, ParentEscapeIsRefused) {
    std::string dir = test::make_temp_dir("sandbox-dotdot");
    expect_refused(scene_with_buffer(dir, "../secret.bin", dir + "/secret.bin"), "leaves the scene folder");
    expect_refused(scene_with_buffer(dir, "data/../../secret.bin", dir + "/secret.bin"), "leaves the scene folder");
    expect_refused(scene_with_buffer(dir, "%2E%2E/secret.bin", dir + "/secret.bin"), "leaves the scene folder");
}

TEST(Sandbox, AbsolutePathsAndSchemesAreRefused) {
    std::string dir = test::make_temp_dir("sandbox-abs");
    expect_refused(scene_with_buffer(dir, dir + "/secret.bin", dir + "/secret.bin"), "absolute uri");
    expect_refused(scene_with_buffer(dir, "file://" + dir + "/secret.bin", dir + "/secret.bin"), "scheme");
    expect_refused(scene_with_buffer(dir, "http://example.com/x.bin", dir + "/secret.bin"), "scheme");
}

TEST(Sandbox, SymlinkPointingOutsideIsRefused) {
    std::string dir = test::make_temp_dir("sandbox-link");
    std::string path = scene_with_buffer(dir, "link.bin", dir + "/outside/real.bin");
    fs::create_symlink(dir + "/outside/real.bin", dir + "/scene/link.bin");
    expect_refused(path, "not found");
}

TEST(Sandbox, CurrentDirectoryIsNotSearched) {
    // tinygltf 2.7 also looks for buffers in ".": put the buffer only in the working directory.
    std::string dir = test::make_temp_dir("sandbox-cwd");
    std::string path = scene_with_buffer(dir, "cwd_only.bin", dir + "/cwd/cwd_only.bin");
    auto old = fs::current_path();
    fs::current_path(dir + "/cwd");
    try {
        load_scene(path);
        ADD_FAILURE() << "the buffer was found in the current directory";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
    }
    fs::current_path(old);
}

TEST(Sandbox, MemoryLoadsRefuseEveryExternalUri) {
    test::TestScene sc = test::glass_box_scene();
    sc.buffer_uri = "box.bin";
    std::string json = test::to_gltf_json(sc);
    EXPECT_THROW(load_scene_from_memory(reinterpret_cast<const uint8_t*>(json.data()), json.size(), "mem", false),
                 Error);
    sc.buffer_uri.clear();
    json = test::to_gltf_json(sc);
    EXPECT_EQ(load_scene_from_memory(reinterpret_cast<const uint8_t*>(json.data()), json.size(), "mem", false)
                  .triangle_count(),
              12u);
}

}  // namespace snell

namespace snell {

TEST(FuzzRegressions, EveryStoredCrashInputIsRejectedCleanly) {
    // Inputs the fuzzer once crashed on (tests/fuzz/regressions): each must now load or throw snell::Error, in
    // every build, not only under the sanitizers.
    int n = 0;
    for (const auto& e : fs::directory_iterator(std::string(SNELL_SOURCE_DIR) + "/tests/fuzz/regressions")) {
        std::ifstream f(e.path(), std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        for (bool binary : {true, false}) {
            try {
                (void)load_scene_from_memory(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "regression",
                                             binary);
            } catch (const Error&) {
            }
        }
        ++n;
    }
    EXPECT_GT(n, 0);
}

}  // namespace snell
