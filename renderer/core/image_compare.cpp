// Statistical and tolerance image comparison (see image_compare.h for the policies).
#include "core/image_compare.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace snell {

double sidak_z_threshold(double alpha, size_t tests) {
    // Per-test two-sided level p = 1 − (1 − α)^(1/n); find z with erfc(z/√2) = p by bisection.
    double p = -std::expm1(std::log1p(-alpha) / double(std::max<size_t>(tests, 1)));
    double lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; ++i) {
        double mid = 0.5 * (lo + hi);
        if (std::erfc(mid / std::sqrt(2.0)) > p) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

namespace {

/// The variance of pixel-channel i of A − B from the variance images (an absent one counts as exact).
double difference_variance(const CompareOptions& o, size_t i) {
    return (o.var_a ? double(o.var_a->rgb[i]) : 0.0) + (o.var_b ? double(o.var_b->rgb[i]) : 0.0);
}

/// Whether a difference d with variance var passes at |z| <= limit. Zero variance means both estimates are
/// exact: they must then agree to float rounding (1e-6 relative).
bool z_passes(double d, double var, double limit, double a, double b) {
    if (!(var >= 0) || !std::isfinite(var)) return false;
    if (var == 0) return std::abs(d) <= 1e-6 * std::max(std::abs(a), std::abs(b)) + 1e-30;
    return std::abs(d) / std::sqrt(var) <= limit;
}

/// The image-mean test: per channel, Σ(a − b)/n against its variance Σ(var_a + var_b)/n², the image mean of n
/// independent pixels. In double throughout: 0.5% of a mean is far above float rounding, but a float sum over
/// 10⁵ pixels would not be.
void image_mean_test(const Image& a, const Image& b, const CompareOptions& o, CompareResult& r) {
    glm::dvec3 sum_a(0.0), sum_b(0.0), sum_var(0.0);
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        sum_a[int(i % 3)] += a.rgb[i];
        sum_b[int(i % 3)] += b.rgb[i];
        sum_var[int(i % 3)] += difference_variance(o, i);
    }
    const double n = double(a.pixel_count());
    r.mean_z_threshold = sidak_z_threshold(o.alpha, 3);
    r.mean_pass = true;
    for (int k = 0; k < 3; ++k) {
        double d = (sum_a[k] - sum_b[k]) / n, var = sum_var[k] / (n * n);
        r.mean_z[k] = var > 0 ? d / std::sqrt(var) : (d == 0 ? 0.0 : INFINITY);
        r.mean_pass = r.mean_pass && z_passes(d, var, r.mean_z_threshold, sum_a[k] / n, sum_b[k] / n);
    }
}

/// The block z-test: the means of block×block pixels, whose variance is Σvar/block⁴, every block-channel
/// against the Šidák limit over all of them; passes when at least min_pass_fraction of them pass.
void block_test(const Image& a, const Image& b, const CompareOptions& o, CompareResult& r) {
    const int s = o.block, bw = a.width / s, bh = a.height / s;
    r.block = s;
    r.blocks_tested = size_t(bw) * size_t(bh) * 3;
    if (r.blocks_tested == 0) return;  // smaller than one block: nothing to test
    r.block_z_threshold = sidak_z_threshold(o.alpha, r.blocks_tested);
    const double n = double(s) * double(s);
    for (int by = 0; by < bh; ++by)
        for (int bx = 0; bx < bw; ++bx)
            for (int k = 0; k < 3; ++k) {
                double sum_a = 0, sum_b = 0, sum_var = 0;
                for (int y = by * s; y < (by + 1) * s; ++y)
                    for (int x = bx * s; x < (bx + 1) * s; ++x) {
                        size_t i = 3 * (size_t(y) * size_t(a.width) + size_t(x)) + size_t(k);
                        sum_a += a.rgb[i], sum_b += b.rgb[i], sum_var += difference_variance(o, i);
                    }
                double d = (sum_a - sum_b) / n, var = sum_var / (n * n);
                bool pass = z_passes(d, var, r.block_z_threshold, sum_a / n, sum_b / n);
                r.blocks_failing += !pass;
                double z = var > 0 ? std::abs(d) / std::sqrt(var) : (pass ? 0.0 : INFINITY);
                if (std::isnan(z)) z = INFINITY;  // a non-finite block is the worst
                if (z > r.worst_block_z) {
                    r.worst_block_z = z;
                    r.worst_block_x = bx, r.worst_block_y = by, r.worst_block_channel = k;
                }
            }
    r.block_fail_fraction = double(r.blocks_failing) / double(r.blocks_tested);
    r.block_pass = (1.0 - r.block_fail_fraction) >= o.min_pass_fraction;
}

}  // namespace

size_t count_nonfinite(const Image& image) {
    size_t n = 0;
    for (float v : image.rgb)
        if (!std::isfinite(v)) ++n;
    return n;
}

CompareResult compare_images(const Image& a, const Image& b, const CompareOptions& o) {
    CompareResult r;
    r.same_size = a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size();
    if (!r.same_size) return r;
    const bool z = o.var_a || o.var_b;
    auto same_shape = [&](const Image* v) { return !v || (v->width == a.width && v->height == a.height); };
    if (!same_shape(o.var_a) || !same_shape(o.var_b)) throw Error("variance image size differs from its image");
    r.used_z_test = z;
    r.nonfinite_a = count_nonfinite(a);
    r.nonfinite_b = count_nonfinite(b);
    r.mean_a = a.mean();
    r.mean_b = b.mean();
    const size_t n = a.rgb.size();
    r.tested = n;
    r.z_threshold = z ? sidak_z_threshold(o.alpha, n) : 0.0;
    double sum_abs = 0, sum_sq = 0, sum_ref = 0;
    for (size_t i = 0; i < n; ++i) {
        double va = a.rgb[i], vb = b.rgb[i];
        if (!std::isfinite(va) || !std::isfinite(vb)) {
            ++r.failing;
            continue;
        }
        double d = std::abs(va - vb);
        sum_abs += d, sum_sq += d * d, sum_ref += std::abs(vb);
        if (d > r.max_abs_error) {
            r.max_abs_error = d;
            r.worst_channel = int(i % 3);
            r.worst_x = int((i / 3) % size_t(a.width));
            r.worst_y = int((i / 3) / size_t(a.width));
        }
        bool pass = z ? z_passes(d, difference_variance(o, i), r.z_threshold, va, vb)
                      : d <= o.abs_tol + o.rel_tol * std::abs(vb);
        if (!pass) ++r.failing;
    }
    r.mean_abs_error = n ? sum_abs / double(n) : 0.0;
    double mean_ref = n ? sum_ref / double(n) : 0.0;
    r.rel_rmse = mean_ref > 0 ? std::sqrt(sum_sq / double(n)) / mean_ref : (sum_sq > 0 ? INFINITY : 0.0);
    r.fail_fraction = n ? double(r.failing) / double(n) : 0.0;
    bool finite = r.nonfinite_a == 0 && r.nonfinite_b == 0;
    r.pixel_pass = z ? (1.0 - r.fail_fraction) >= o.min_pass_fraction : r.fail_fraction <= o.max_fail_fraction;
    if (z) image_mean_test(a, b, o, r);
    if (z && o.block > 0) block_test(a, b, o, r);
    r.match = finite && r.pixel_pass && r.mean_pass && r.block_pass;
    return r;
}

std::string CompareResult::report() const {
    std::ostringstream s;
    if (!same_size) {
        s << "verdict: DIFFERENT (image sizes differ)\n";
        return s.str();
    }
    char buf[512];
    std::snprintf(buf, sizeof buf, "mean A: %.6g %.6g %.6g\nmean B: %.6g %.6g %.6g\n", mean_a.x, mean_a.y, mean_a.z,
                  mean_b.x, mean_b.y, mean_b.z);
    s << buf;
    std::snprintf(buf, sizeof buf, "mean abs error: %.6g\nmax abs error: %.6g at pixel (%d, %d) channel %c\n",
                  mean_abs_error, max_abs_error, worst_x, worst_y, "RGB"[worst_channel]);
    s << buf;
    std::snprintf(buf, sizeof buf, "relative RMSE: %.6g\n", rel_rmse);
    s << buf;
    const char* outcome[2] = {"FAIL", "pass"};
    if (used_z_test)
        std::snprintf(buf, sizeof buf,
                      "z-test: |z| limit %.3f (Sidak), failing %zu of %zu pixel-channels (%.4f%%): %s\n", z_threshold,
                      failing, tested, 100.0 * fail_fraction, outcome[pixel_pass]);
    else
        std::snprintf(buf, sizeof buf, "tolerance test: failing %zu of %zu pixel-channels (%.4f%%): %s\n", failing,
                      tested, 100.0 * fail_fraction, outcome[pixel_pass]);
    s << buf;
    if (used_z_test) {
        std::snprintf(buf, sizeof buf, "image-mean test: z %.3f %.3f %.3f, |z| limit %.3f (Sidak, 3 channels): %s\n",
                      mean_z.x, mean_z.y, mean_z.z, mean_z_threshold, outcome[mean_pass]);
        s << buf;
    }
    if (used_z_test && block > 0) {
        if (blocks_tested == 0)
            std::snprintf(buf, sizeof buf, "block z-test (%dx%d): the image is smaller than one block\n", block, block);
        else
            std::snprintf(buf, sizeof buf,
                          "block z-test (%dx%d): |z| limit %.3f (Sidak), failing %zu of %zu block-channels "
                          "(%.4f%%), worst |z| %.3f at block (%d, %d) channel %c: %s\n",
                          block, block, block_z_threshold, blocks_failing, blocks_tested, 100.0 * block_fail_fraction,
                          worst_block_z, worst_block_x, worst_block_y, "RGB"[worst_block_channel], outcome[block_pass]);
        s << buf;
    }
    if (nonfinite_a || nonfinite_b) s << "non-finite values: A " << nonfinite_a << ", B " << nonfinite_b << "\n";
    s << "verdict: " << (match ? "MATCH" : "DIFFERENT") << "\n";
    return s.str();
}

double mean_ssim(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) throw Error("SSIM: sizes differ");
    auto luminance = [](const Image& img) {
        std::vector<double> y(img.pixel_count());
        for (size_t i = 0; i < y.size(); ++i) {
            glm::vec3 t = tone_map(glm::vec3(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]),
                                   ToneMapper::pbr_neutral, 0.0f);
            y[i] = 0.2126 * srgb_encode(t.r) + 0.7152 * srgb_encode(t.g) + 0.0722 * srgb_encode(t.b);
        }
        return y;
    };
    std::vector<double> ya = luminance(a), yb = luminance(b);
    const int win = std::min({8, a.width, a.height}), stride = std::max(1, win / 2);
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    double sum = 0;
    int count = 0;
    for (int y0 = 0; y0 + win <= a.height; y0 += stride)
        for (int x0 = 0; x0 + win <= a.width; x0 += stride) {
            double ma = 0, mb = 0, va = 0, vb = 0, cov = 0;
            const double n = double(win * win);
            for (int y = y0; y < y0 + win; ++y)
                for (int x = x0; x < x0 + win; ++x)
                    ma += ya[size_t(y) * size_t(a.width) + size_t(x)],
                        mb += yb[size_t(y) * size_t(a.width) + size_t(x)];
            ma /= n, mb /= n;
            for (int y = y0; y < y0 + win; ++y)
                for (int x = x0; x < x0 + win; ++x) {
                    double da = ya[size_t(y) * size_t(a.width) + size_t(x)] - ma,
                           db = yb[size_t(y) * size_t(a.width) + size_t(x)] - mb;
                    va += da * da, vb += db * db, cov += da * db;
                }
            va /= n - 1, vb /= n - 1, cov /= n - 1;
            sum += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
            ++count;
        }
    return count ? sum / count : 1.0;
}

Image difference_image(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) throw Error("difference image: sizes differ");
    Image d(a.width, a.height);
    for (size_t i = 0; i < a.rgb.size(); ++i) d.rgb[i] = std::abs(a.rgb[i] - b.rgb[i]);
    return d;
}

Image block_means(const Image& image, int block) {
    Image out(image.width / block, image.height / block);
    const double inv = 1.0 / double(block * block);
    for (int by = 0; by < out.height; ++by)
        for (int bx = 0; bx < out.width; ++bx) {
            glm::dvec3 sum(0.0);
            for (int y = 0; y < block; ++y)
                for (int x = 0; x < block; ++x) sum += glm::dvec3(image.at(bx * block + x, by * block + y));
            out.set(bx, by, glm::vec3(sum * inv));
        }
    return out;
}

Image block_mean_variances(const Image& variance, int block) {
    Image out = block_means(variance, block);
    for (float& v : out.rgb) v /= float(block * block);  // mean of n variances / n = Σvar / n²
    return out;
}

}  // namespace snell
