// A small log–log line plot written as SVG (and converted to PNG with ImageMagick's `convert` when it is
// installed): error against time, one curve per backend and method, with the 1% and 5% levels marked.
#pragma once

#include <string>
#include <vector>

namespace snell::app {

struct PlotCurve {
    std::string label;
    std::vector<double> x, y;  ///< positive values (log axes)
};

/// Writes `path` (.svg); returns false when there is nothing positive to plot. `y_marks` are dashed levels labelled
/// as percentages; `y_floor` > 0 draws a dotted "reference noise" level (the error a perfect renderer would show).
bool write_loglog_svg(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<PlotCurve>& curves,
                      const std::vector<double>& y_marks, double y_floor = 0);

/// Converts an SVG to PNG with ImageMagick; false when `convert` is missing or fails (the SVG remains).
bool svg_to_png(const std::string& svg, const std::string& png);

}  // namespace snell::app
