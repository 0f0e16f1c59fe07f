// Test support: statistical render comparison.
#include "tests/support/render_compare.h"

#include "core/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace snell::test {

StatCompare compare_statistically(const Image& a, const Image& var_a, const Image& b, const Image& var_b, int block,
                                  double alpha) {
    StatCompare r;
    Image ma = block > 1 ? block_means(a, block) : a, mb = block > 1 ? block_means(b, block) : b;
    Image va = block > 1 ? block_mean_variances(var_a, block) : var_a,
          vb = block > 1 ? block_mean_variances(var_b, block) : var_b;
    r.tests = ma.rgb.size();
    r.z_limit = sidak_z_threshold(alpha, r.tests);
    for (size_t i = 0; i < r.tests; ++i) {
        double d = double(ma.rgb[i]) - double(mb.rgb[i]);
        double v = double(va.rgb[i]) + double(vb.rgb[i]);
        if (!std::isfinite(d) || !std::isfinite(v)) {
            ++r.nonfinite, ++r.failing;
            continue;
        }
        double z = v > 0 ? std::abs(d) / std::sqrt(v)
                         : (std::abs(d) > 1e-7 * std::abs(double(mb.rgb[i])) + 1e-30 ? INFINITY : 0.0);
        r.max_z = std::max(r.max_z, z);
        if (z > r.z_limit) ++r.failing;
    }
    r.pass_fraction = r.tests ? 1.0 - double(r.failing) / double(r.tests) : 0.0;
    r.mean_a = a.mean();
    r.mean_b = b.mean();
    glm::dvec3 var_sum(0.0);
    for (size_t p = 0; p < a.pixel_count(); ++p)
        for (int k = 0; k < 3; ++k)
            var_sum[k] += double(var_a.rgb[3 * p + size_t(k)]) + double(var_b.rgb[3 * p + size_t(k)]);
    r.mean_sigma = glm::sqrt(var_sum) / double(a.pixel_count());
    return r;
}

std::string StatCompare::report() const {
    std::ostringstream s;
    s << "block-channels " << tests << ", failing " << failing << " (|z| > " << z_limit << "), max |z| " << max_z
      << ", non-finite " << nonfinite << "; means A (" << mean_a.x << ", " << mean_a.y << ", " << mean_a.z << ") B ("
      << mean_b.x << ", " << mean_b.y << ", " << mean_b.z << ") sigma (" << mean_sigma.x << ", " << mean_sigma.y << ", "
      << mean_sigma.z << ")";
    return s.str();
}

ZSpread z_spread(const Image& a, const Image& var_a, const Image& b, const Image& var_b) {
    ZSpread r;
    double sum = 0, sum2 = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        double v = double(var_a.rgb[i]) + double(var_b.rgb[i]);
        if (!(v > 0)) continue;
        double z = (double(a.rgb[i]) - double(b.rgb[i])) / std::sqrt(v);
        sum += z, sum2 += z * z, ++r.count;
    }
    if (r.count > 1) {
        r.mean = sum / double(r.count);
        r.sd = std::sqrt(std::max(0.0, (sum2 - sum * r.mean) / double(r.count - 1)));
    }
    return r;
}

PairedMean compare_paired_means(const Image& a, const Image& b) {
    PairedMean r;
    if (a.width != b.width || a.height != b.height || a.pixel_count() == 0) return r;
    const double n = double(a.pixel_count());
    glm::dvec3 sum_d2(0.0);
    for (size_t i = 0; i < a.pixel_count(); ++i)
        for (int k = 0; k < 3; ++k) {
            double va = a.rgb[3 * i + k], vb = b.rgb[3 * i + k];
            r.mean_a[k] += va / n, r.mean_b[k] += vb / n;
            sum_d2[k] += (va - vb) * (va - vb);
        }
    for (int k = 0; k < 3; ++k) r.sigma[k] = std::sqrt(sum_d2[k]) / n;
    return r;
}

bool PairedMean::within(double floor, double z) const {
    for (int k = 0; k < 3; ++k) {
        double d = mean_a[k] - mean_b[k];
        if (!(std::abs(d) <= std::max(floor * std::abs(mean_b[k]), z * sigma[k]))) return false;
    }
    return true;
}

double PairedMean::max_relative_sigma() const {
    double worst = 0;
    for (int k = 0; k < 3; ++k) worst = std::max(worst, sigma[k] / std::max(std::abs(mean_b[k]), 1e-300));
    return worst;
}

std::string PairedMean::report() const {
    std::ostringstream o;
    o << "paired means:";
    for (int k = 0; k < 3; ++k)
        o << (k ? "," : "") << " ratio " << mean_a[k] / mean_b[k] << " (σ " << 100 * sigma[k] / std::abs(mean_b[k])
          << "%)";
    return o.str();
}

Image scaled(const Image& img, double factor) {
    Image out = img;
    for (float& v : out.rgb) v = float(double(v) * factor);
    return out;
}

std::string write_failure_images(const std::string& tag, const Image& a, const Image& b) {
    const char* env = std::getenv("SNELL_TEST_OUTPUT");
    std::filesystem::path dir =
        env ? std::filesystem::path(env) : std::filesystem::temp_directory_path() / "snell-test-failures";
    std::filesystem::create_directories(dir);
    write_image((dir / (tag + "_rendered.exr")).string(), a);
    write_image((dir / (tag + "_reference.exr")).string(), b);
    if (a.width == b.width && a.height == b.height)
        write_image((dir / (tag + "_difference.exr")).string(), difference_image(a, b));
    return dir.string();
}

}  // namespace snell::test
