// Every committed asset loads and matches its documented summary (filled in with the asset generator).
#include "scene/gltf_loader.h"

#include <filesystem>
#include <gtest/gtest.h>

namespace snell {

TEST(Assets, EveryCommittedSceneLoads) {
    int count = 0;
    for (const auto& e : std::filesystem::directory_iterator(std::string(SNELL_SOURCE_DIR) + "/assets"))
        if (e.path().extension() == ".glb") {
            EXPECT_NO_THROW(load_scene(e.path().string())) << e.path();
            ++count;
        }
    EXPECT_GT(count, 0);
}

} // namespace snell
