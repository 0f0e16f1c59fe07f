// The viewer script parser (app/viewer/script.cpp): valid scripts parse, and every malformed or out-of-range line
// is a one-line error naming the script and the line — including values the viewer's integer conversions would
// overflow.
#include "app/viewer/script.h"
#include "core/error.h"

#include <gtest/gtest.h>
#include <string>

namespace snell {

namespace {

/// The error parse_script_text throws for `text`, or "" when it parses.
std::string error_of(const std::string& text) {
    try {
        app::parse_script_text(text, "s.txt");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(ViewerScript, ParsesCommandsAndComments) {
    auto cmds = app::parse_script_text("frames 3 # warm up\nspp 16\n\nresize 640 480\nmethod naive\n", "s.txt");
    ASSERT_EQ(cmds.size(), 4u);
    EXPECT_EQ(cmds[0].name, "frames");
    EXPECT_EQ(cmds[2].args.size(), 2u);
    EXPECT_EQ(cmds[3].line, 5);
}

TEST(ViewerScript, RefusesMalformedAndOutOfRangeLinesNamingTheLine) {
    for (const char* bad : {"frobnicate\n", "frames\n", "frames x\n", "frames -1\n", "frames 1e12\n", "spp 1e20\n",
                            "resize 0 10\n", "resize 1e10 1\n", "resize 10 20000\n", "frames nan\n"}) {
        std::string e = error_of(std::string("spp 1\n") + bad);
        EXPECT_NE(e, "") << bad;
        EXPECT_NE(e.find("s.txt"), std::string::npos) << e;
        EXPECT_NE(e.find("line 2"), std::string::npos) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
    // The largest accepted values.
    EXPECT_EQ(error_of("frames 16777216\nspp 16777216\nresize 16384 16384\n"), "");
}

}  // namespace snell
