// What the viewer puts on screen, without a window: the row map that shows only rendered rows during a first pass
// (app/viewer/display_rows.cpp) and the overlay's line per light (app/viewer/overlay_text.cpp).
#include "app/viewer/display_rows.h"
#include "app/viewer/overlay_text.h"

#include <algorithm>
#include <cstdlib>
#include <gtest/gtest.h>
#include <numeric>
#include <set>

namespace snell {

TEST(ViewerDisplay, NothingFinishedShowsNothing) {
    EXPECT_TRUE(app::nearest_finished_rows({}, 100).empty());
    EXPECT_TRUE(app::nearest_finished_rows({150, 200}, 100).empty());  // rows past the image are not rows of it
}

TEST(ViewerDisplay, EveryRowFinishedIsTheIdentity) {
    std::vector<uint32_t> all(37);
    std::iota(all.begin(), all.end(), 0u);
    std::reverse(all.begin(), all.end());  // any order
    std::vector<uint32_t> map = app::nearest_finished_rows(all, 37);
    ASSERT_EQ(map.size(), 37u);
    for (uint32_t y = 0; y < 37; ++y) EXPECT_EQ(map[y], y);
}

TEST(ViewerDisplay, EachRowShowsTheNearestFinishedRow) {
    std::vector<uint32_t> map = app::nearest_finished_rows({3, 10}, 16);
    const uint32_t expected[16] = {3, 3, 3, 3, 3, 3, 3, 10, 10, 10, 10, 10, 10, 10, 10, 10};  // 6.5 is the midpoint
    for (uint32_t y = 0; y < 16; ++y) EXPECT_EQ(map[y], expected[y]) << y;
}

TEST(ViewerDisplay, APartialFirstPassIsShownOnlyThroughItsRows) {
    // The GPU pass order (layouts.h): pass row k is image row (k·S) mod H with S coprime to H. After any number
    // of finished rows, every screen row shows one of them and no row is farther from its source than the
    // largest gap between finished rows allows.
    const uint32_t height = 120, stride = 73;  // 73 ≈ 120/φ, coprime to 120
    for (uint32_t done = 1; done <= height; done += 7) {
        std::vector<uint32_t> finished;
        for (uint32_t k = 0; k < done; ++k) finished.push_back(k * stride % height);
        std::set<uint32_t> set(finished.begin(), finished.end());
        std::vector<uint32_t> map = app::nearest_finished_rows(finished, height);
        ASSERT_EQ(map.size(), height);
        for (uint32_t y = 0; y < height; ++y) {
            ASSERT_TRUE(set.count(map[y])) << "row " << y << " shows unrendered row " << map[y] << " after " << done;
            for (uint32_t r : finished) EXPECT_LE(std::abs(int(map[y]) - int(y)), std::abs(int(r) - int(y)));
        }
    }
}

TEST(ViewerDisplay, OverlaySaysWhichKindEachLightIs) {
    Scene s;
    Light point, sphere, fallback;
    point.name = "lamp";
    sphere.name = "bulb";
    sphere.radius = 0.05;
    fallback.name = "default light";
    fallback.radius = 0.1;
    fallback.is_default = true;
    s.lights = {point, sphere};
    std::vector<std::string> lines = app::light_overlay_lines(s);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NE(lines[0].find("light 0 'lamp': point"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("moved by Ctrl-drag"), std::string::npos) << lines[0];
    EXPECT_NE(lines[1].find("light 1 'bulb': sphere, radius 0.05"), std::string::npos) << lines[1];
    s.lights = {fallback};
    lines = app::light_overlay_lines(s);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NE(lines[0].find("default sphere"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("the file has no light"), std::string::npos) << lines[0];
    EXPECT_EQ(lines[0].find("Ctrl-drag"), std::string::npos) << lines[0];  // the only light: nothing to tell apart
}

} // namespace snell
