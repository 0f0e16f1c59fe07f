// Viewer script parsing.
#include "app/viewer/script.h"

#include "core/error.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace snell::app {

namespace {

struct Signature {
    size_t numbers;  ///< leading numeric arguments
    size_t words;    ///< then word arguments
};

const std::map<std::string, Signature>& signatures() {
    static const std::map<std::string, Signature> s = {
        {"frames", {1, 0}},  {"spp", {1, 0}},      {"orbit", {2, 0}},      {"pan", {2, 0}},        {"zoom", {1, 0}},
        {"reset", {0, 0}},   {"light", {3, 0}},    {"light-drag", {2, 0}}, {"light-push", {1, 0}}, {"method", {0, 1}},
        {"compare", {0, 1}}, {"exposure", {1, 0}}, {"tonemap", {0, 1}},    {"resize", {2, 0}},     {"minimize", {0, 0}},
        {"restore", {0, 0}}, {"overlay", {0, 1}},  {"screenshot", {0, 1}},
    };
    return s;
}

bool is_number(const std::string& s) {
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0' && std::isfinite(v);
}

}  // namespace

std::vector<ScriptCommand> parse_script(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw Error(path + ": cannot open the viewer script");
    std::ostringstream text;
    text << f.rdbuf();
    return parse_script_text(text.str(), path);
}

std::vector<ScriptCommand> parse_script_text(const std::string& text, const std::string& path) {
    std::istringstream f(text);
    std::vector<ScriptCommand> out;
    std::string line;
    int n = 0;
    while (std::getline(f, line)) {
        ++n;
        if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream in(line);
        ScriptCommand c;
        c.line = n;
        if (!(in >> c.name)) continue;
        for (std::string a; in >> a;) c.args.push_back(a);
        std::string where = "line " + std::to_string(n);
        auto it = signatures().find(c.name);
        if (it == signatures().end()) fail(path, where, "unknown command '" + c.name + "'");
        if (c.args.size() != it->second.numbers + it->second.words)
            fail(path, where,
                 "'" + c.name + "' takes " + std::to_string(it->second.numbers + it->second.words) + " arguments");
        for (size_t i = 0; i < it->second.numbers; ++i)
            if (!is_number(c.args[i])) fail(path, where, "'" + c.args[i] + "' is not a number");
        // The viewer converts these to 32-bit integers: frames and spp up to 2^24 (the render command's own spp
        // limit), window sizes up to 16384 (the largest image snell writes); beyond that the conversion would
        // overflow (found by fuzz_viewer_script's review: `frames 1e12`).
        auto arg = [&](size_t i) { return std::atof(c.args[i].c_str()); };
        if (((c.name == "frames" || c.name == "spp") && (arg(0) < 0 || arg(0) > double(1 << 24))) ||
            (c.name == "resize" && (arg(0) < 1 || arg(1) < 1 || arg(0) > 16384 || arg(1) > 16384)))
            fail(path, where, "value out of range");
        out.push_back(c);
    }
    return out;
}

double script_number(const ScriptCommand& c, size_t i) { return std::atof(c.args.at(i).c_str()); }

}  // namespace snell::app
