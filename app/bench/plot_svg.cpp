// SVG log–log plots for `snell bench`.
#include "app/bench/plot_svg.h"

#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace snell::app {

namespace {

const char* k_colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string escape(const std::string& s) {
    std::string o;
    for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    return o;
}

}  // namespace

bool write_loglog_svg(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<PlotCurve>& curves,
                      const std::vector<double>& y_marks, double y_floor) {
    double x0 = 1e300, x1 = 0, y0 = 1e300, y1 = 0;
    for (const PlotCurve& c : curves)
        for (size_t i = 0; i < c.x.size(); ++i)
            if (c.x[i] > 0 && c.y[i] > 0)
                x0 = std::min(x0, c.x[i]), x1 = std::max(x1, c.x[i]), y0 = std::min(y0, c.y[i]),
                y1 = std::max(y1, c.y[i]);
    if (!(x1 > 0)) return false;
    for (double m : y_marks) y0 = std::min(y0, m), y1 = std::max(y1, m);
    if (y_floor > 0) y0 = std::min(y0, y_floor), y1 = std::max(y1, y_floor);
    // Whole decades around the data.
    double lx0 = std::floor(std::log10(x0)), lx1 = std::ceil(std::log10(x1)), ly0 = std::floor(std::log10(y0)),
           ly1 = std::ceil(std::log10(y1));
    if (lx1 <= lx0) lx1 = lx0 + 1;
    if (ly1 <= ly0) ly1 = ly0 + 1;
    const double W = 720, H = 480, L = 80, R = 200, T = 40, B = 60;
    auto px = [&](double x) { return L + (std::log10(x) - lx0) / (lx1 - lx0) * (W - L - R); };
    auto py = [&](double y) { return H - B - (std::log10(y) - ly0) / (ly1 - ly0) * (H - T - B); };
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    s << "<text x=\"" << W / 2 - 100 << "\" y=\"24\" font-size=\"15\">" << escape(title) << "</text>\n";
    for (double d = lx0; d <= lx1; ++d) {
        s << "<line x1=\"" << px(std::pow(10, d)) << "\" y1=\"" << T << "\" x2=\"" << px(std::pow(10, d)) << "\" y2=\""
          << H - B << "\" stroke=\"#ddd\"/>\n";
        s << "<text x=\"" << px(std::pow(10, d)) - 12 << "\" y=\"" << H - B + 18 << "\">1e" << int(d) << "</text>\n";
    }
    for (double d = ly0; d <= ly1; ++d) {
        s << "<line x1=\"" << L << "\" y1=\"" << py(std::pow(10, d)) << "\" x2=\"" << W - R << "\" y2=\""
          << py(std::pow(10, d)) << "\" stroke=\"#ddd\"/>\n";
        s << "<text x=\"" << L - 40 << "\" y=\"" << py(std::pow(10, d)) + 4 << "\">1e" << int(d) << "</text>\n";
    }
    for (double m : y_marks) {
        s << "<line x1=\"" << L << "\" y1=\"" << py(m) << "\" x2=\"" << W - R << "\" y2=\"" << py(m)
          << "\" stroke=\"#888\" stroke-dasharray=\"4 4\"/>\n";
        s << "<text x=\"" << W - R + 4 << "\" y=\"" << py(m) + 4 << "\" fill=\"#666\">" << m * 100 << "%</text>\n";
    }
    if (y_floor > 0) {
        s << "<line x1=\"" << L << "\" y1=\"" << py(y_floor) << "\" x2=\"" << W - R << "\" y2=\"" << py(y_floor)
          << "\" stroke=\"#c33\" stroke-dasharray=\"1 3\"/>\n";
        s << "<text x=\"" << W - R + 4 << "\" y=\"" << py(y_floor) + 4 << "\" fill=\"#c33\">reference noise</text>\n";
    }
    s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
      << "\" fill=\"none\" stroke=\"black\"/>\n";
    s << "<text x=\"" << (L + W - R) / 2 - 40 << "\" y=\"" << H - 16 << "\">" << escape(x_label) << "</text>\n";
    s << "<text transform=\"translate(20," << (T + H - B) / 2 + 60 << ") rotate(-90)\">" << escape(y_label)
      << "</text>\n";
    for (size_t c = 0; c < curves.size(); ++c) {
        const char* col = k_colours[c % 8];
        std::ostringstream pts;
        for (size_t i = 0; i < curves[c].x.size(); ++i)
            if (curves[c].x[i] > 0 && curves[c].y[i] > 0) pts << px(curves[c].x[i]) << "," << py(curves[c].y[i]) << " ";
        s << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"2\" points=\"" << pts.str() << "\"/>\n";
        for (size_t i = 0; i < curves[c].x.size(); ++i)
            if (curves[c].x[i] > 0 && curves[c].y[i] > 0)
                s << "<circle cx=\"" << px(curves[c].x[i]) << "\" cy=\"" << py(curves[c].y[i]) << "\" r=\"3\" fill=\""
                  << col << "\"/>\n";
        double ly = T + 16 + 18.0 * double(c);
        s << "<line x1=\"" << W - R + 40 << "\" y1=\"" << ly << "\" x2=\"" << W - R + 60 << "\" y2=\"" << ly
          << "\" stroke=\"" << col << "\" stroke-width=\"2\"/><text x=\"" << W - R + 64 << "\" y=\"" << ly + 4 << "\">"
          << escape(curves[c].label) << "</text>\n";
    }
    s << "</svg>\n";
    write_file_atomic(path, s.str());
    return true;
}

bool svg_to_png(const std::string& svg, const std::string& png) {
    std::string cmd = "convert '" + svg + "' '" + png + "' > /dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
}

}  // namespace snell::app
