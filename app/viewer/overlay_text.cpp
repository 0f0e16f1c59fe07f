// The overlay's light lines.
#include "app/viewer/overlay_text.h"

#include "core/math.h"

#include <cstdio>

namespace snell::app {

std::vector<std::string> light_overlay_lines(const Scene& scene) {
    std::vector<std::string> lines;
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& l = scene.lights[i];
        char buf[256];
        std::snprintf(buf, sizeof buf, "light %zu '%s': %s", i, l.name.c_str(), light_kind(l).c_str());
        std::string line = buf;
        if (l.radius > 0) {
            std::snprintf(buf, sizeof buf, ", radius %.3g", l.radius);
            line += buf;
        }
        if (l.type == LightType::spot) {
            std::snprintf(buf, sizeof buf, ", cone %.3g-%.3g deg", l.inner_cone * 180 / k_pi,
                          l.outer_cone * 180 / k_pi);
            line += buf;
        }
        if (l.type != LightType::point) {  // directional and spot lights shine along a direction
            std::snprintf(buf, sizeof buf, ", along (%.3f, %.3f, %.3f)", l.direction.x, l.direction.y, l.direction.z);
            line += buf;
        }
        if (l.is_default) line += " (the file has no light; --no-default-light)";
        if (i == 0 && l.at_infinity()) line += " (Ctrl-drag turns it)";
        else if (i == 0 && scene.lights.size() > 1) line += " (moved by Ctrl-drag)";
        lines.push_back(line);
    }
    return lines;
}

}  // namespace snell::app
