// The speed-against-error benchmark (see bench.h).
#include "app/bench/bench.h"
#include "app/bench/error_curve.h"
#include "app/progress.h"

#include "app/bench/plot_svg.h"
#include "core/error.h"
#include "core/image.h"
#include "core/image_compare.h"
#include "render/renderer.h"
#include "scene/gltf_loader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

namespace snell::app {

namespace fs = std::filesystem;

namespace {

/// The paper's figures for the analogues (W09: CPU 512², 64 spp on 8 cores; GPU GTX 280 frame rates).
const std::map<std::string, std::string>& paper_notes() {
    static const std::map<std::string, std::string> m = {
        {"teapot", "W09 CPU 15.3 s (512², 64 spp, 8 cores); GPU 10 fps"},
        {"cuboctahedron", "W09 CPU 13.9 s; GPU 7 fps"},
        {"amber", "W09 CPU 19.2 s; GPU 3 fps"},
        {"glass_tile", "W09 CPU 66.9 s"},
        {"glass_mosaic", "W09 CPU 87.8 s"},
        {"pool", "W09 CPU 59.4 s; no hierarchy 32x slower, guaranteed oracle 2.4x"},
        {"bumpy_sphere", "W09 CPU 304.3 s (128 spp); path tracing at 16x the time is still noisier"},
    };
    return m;
}

std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

uint64_t fnv1a(const std::string& s, uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

std::string hex(uint64_t v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)v);
    return buf;
}

struct Point {
    uint32_t spp;
    double seconds, samples_per_second, rel_rmse, dssim;
};

struct Curve {
    std::string backend;
    Method method;
    std::string label;  ///< "vulkan walter", or an ablation name
    std::vector<Point> points;
    std::string note;               ///< e.g. why it is missing
    std::string config = "round1";  ///< walter's settings: round1 or converging (apply_config)
};

/// walter's settings for a bench curve: "round1" is the baseline build's estimator (sample, independent samples,
/// a Fresnel choice at every event); "converging" is what the command line defaults to now (Sobol samples, both
/// Fresnel branches at the first event, the `auto` volume estimator with 4 anchors when it integrates).
void apply_config(RenderSettings& s, const std::string& config) {
    s.volume_estimator = VolumeEstimator::sample, s.sampler = Sampler::independent, s.split_depth = 0;
    if (config != "converging") return;
    s.sampler = Sampler::sobol, s.split_depth = 1;
    s.volume_estimator = VolumeEstimator::automatic, s.anchors = 4;
}

std::string method_label(const Curve& c) {
    return std::string(method_name(c.method)) + (c.config == "round1" ? "" : " (" + c.config + ")");
}

std::vector<uint32_t> sweep(uint32_t max_spp) {
    std::vector<uint32_t> s;
    for (uint32_t n = 1; n <= max_spp; n *= 2) s.push_back(n);
    return s;
}

/// %.3g, or %.2f when `fixed`, or %.6g when `precise` (format strings stay literals for -Wformat).
std::string fmt(double v, int style = 0) {
    char buf[64];
    if (style == 1) std::snprintf(buf, sizeof buf, "%.2f", v);
    else if (style == 2) std::snprintf(buf, sizeof buf, "%.6g", v);
    else std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}
constexpr int k_fixed = 1, k_precise = 2;

// --- the stages of one scene's run, in order -------------------------------------------------------------------

/// The reference's settings: CPU walter at o.reference_spp.
RenderSettings reference_settings(const BenchOptions& o) {
    RenderSettings ref_settings;
    ref_settings.width = o.width, ref_settings.height = o.height;
    ref_settings.spp = o.reference_spp, ref_settings.seed = 1000003, ref_settings.volume_samples = o.volume_samples;
    // The reference converges fastest with the converging CPU settings (its noise is the floor under every
    // curve); the curves then reset what they compare (apply_config below).
    apply_config(ref_settings, "converging");
    ref_settings.volume_estimator = VolumeEstimator::integrate;  // the estimator that never spikes, on every scene
    return ref_settings;
}

/// The reference image, its variance and its own noise.
struct Reference {
    Image mean, variance;
    double noise;  ///< the relative RMSE a perfect renderer would still show against it
};

/// The reference: CPU walter, cached by scene bytes + settings.
Reference reference_image(const BenchOptions& o, const Scene& scene, const std::string& path, const std::string& stem,
                          const RenderSettings& ref_settings) {
    std::string key = hex(fnv1a(slurp(path) + "|" + std::to_string(o.width) + "x" + std::to_string(o.height) + "|" +
                                std::to_string(o.reference_spp) + "|" + std::to_string(o.volume_samples) +
                                "|v3-fitted-quadrature"));  // v3: integrate lost its +1% e^{−σt} bias
    fs::path cache = fs::path(o.out) / "cache" / (stem + "-" + key + ".exr");
    fs::path cache_var = fs::path(o.out) / "cache" / (stem + "-" + key + "-variance.exr");
    Image reference, reference_var;
    if (fs::exists(cache) && fs::exists(cache_var)) {
        reference = read_image(cache.string());
        reference_var = read_image(cache_var.string());
        if (reference.metadata["snell.bench_key"] != key) reference = Image();
    }
    if (reference.width == 0) {
        auto t0 = std::chrono::steady_clock::now();
        // A bar with ETA on a terminal, a line every ~10% in a log (the reference is the long part of a run).
        Progress progress("  " + stem + " reference", false);
        RenderResult r = make_renderer(Backend::cpu, scene, ref_settings)->render([&](double f, uint32_t spp) {
            progress.update(f, std::to_string(spp) + "/" + std::to_string(o.reference_spp) + " spp");
        });
        progress.finish(std::to_string(r.spp) + " spp in " +
                        fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) + " s");
        reference = r.mean;
        reference.metadata["snell.bench_key"] = key;
        reference.metadata["snell.spp"] = std::to_string(r.spp);
        reference.metadata["snell.scene"] = path;
        reference.metadata["snell.reference_seconds"] =
            fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        reference_var = r.variance;
        reference_var.metadata["snell.bench_key"] = key;
        write_image(cache_var.string(), reference_var);
        write_image(cache.string(), reference);  // last: a cache entry is complete only with its variance
    }
    // The reference's own noise: the relative RMSE a perfect renderer would still show against it.
    double var_sum = 0;
    for (float v : reference_var.rgb) var_sum += v;
    const double ref_noise = std::sqrt(var_sum / double(std::max<size_t>(1, reference_var.rgb.size()))) /
                             std::max(1e-30, (reference.mean().x + reference.mean().y + reference.mean().z) / 3.0);
    return {std::move(reference), std::move(reference_var), ref_noise};
}

/// One curve per backend, method and (walter) configuration: the error of each snapshot against the reference.
std::vector<Curve> run_sweeps(const BenchOptions& o, const Scene& scene, const std::string& stem, bool sphere,
                              const RenderSettings& ref_settings, const Image& reference, std::ostringstream& csv) {
    std::vector<Curve> curves;
    for (const std::string& backend : o.backends)
        for (Method m : o.methods)
            for (const std::string& config : m == Method::walter ? o.configs : std::vector<std::string>{"round1"}) {
                std::string label = backend + " " + method_name(m) + (config == "round1" ? "" : " (" + config + ")");
                Curve c{backend, m, label, {}, "", config};
                if (m == Method::pathtrace && !sphere) continue;  // pathtrace needs a sphere light
                RenderSettings s = ref_settings;
                apply_config(s, config);
                s.spp = o.max_spp;
                s.seed = 7;
                s.method = m;
                s.time_limit = o.curve_seconds;
                s.snapshots = sweep(o.max_spp);
                RenderResult r;
                try {
                    gpu::ContextOptions co;
                    co.device = o.device;
                    r = make_renderer(backend == "vulkan" ? Backend::vulkan : Backend::cpu, scene, s, co)->render();
                    if (c.note.empty()) c.note = r.device;
                } catch (const Error& e) {
                    c.note = std::string("not run: ") + e.what();
                    curves.push_back(c);
                    std::fprintf(stderr, "  %s: %s\n", c.label.c_str(), c.note.c_str());
                    continue;
                }
                // The powers-of-two snapshots, then the final image when the time limit stopped between two of them
                // (otherwise up to half of each curve's time would go unrecorded).
                std::vector<std::pair<uint32_t, double>> at;
                for (size_t i = 0; i < r.snapshot_spp.size(); ++i)
                    at.emplace_back(r.snapshot_spp[i], r.snapshot_seconds[i]);
                const bool final_point = r.spp > 0 && (at.empty() || r.spp > at.back().first);
                if (final_point) at.emplace_back(r.spp, r.seconds);
                for (size_t i = 0; i < at.size(); ++i) {
                    const Image& mean = i < r.snapshot_means.size() ? r.snapshot_means[i] : r.mean;
                    Point p;
                    p.spp = at[i].first;
                    p.seconds = at[i].second;
                    p.samples_per_second = p.seconds > 0 ? double(p.spp) * o.width * o.height / p.seconds : 0;
                    CompareResult cr = compare_images(mean, reference);
                    p.rel_rmse = cr.rel_rmse;
                    p.dssim = 1.0 - mean_ssim(mean, reference);
                    c.points.push_back(p);
                    csv << stem << "," << backend << "," << method_name(m) << ","
                        << (config == "round1" ? "sweep" : "sweep-" + config) << "," << p.spp << ","
                        << fmt(p.seconds, k_precise) << "," << fmt(p.samples_per_second, k_precise) << ","
                        << fmt(p.rel_rmse, k_precise) << "," << fmt(p.dssim, k_precise) << "\n";
                }
                std::fprintf(stderr, "  %s: %zu points, last %.3g s rel RMSE %.3g\n", c.label.c_str(), c.points.size(),
                             c.points.empty() ? 0.0 : c.points.back().seconds,
                             c.points.empty() ? 0.0 : c.points.back().rel_rmse);
                curves.push_back(c);
            }
    return curves;
}

/// Ablations (CPU walter, method.md §6 and W09's component study).
std::vector<std::pair<std::string, Point>> run_ablations(const BenchOptions& o, const Scene& scene,
                                                         const std::string& stem, const RenderSettings& ref_settings,
                                                         const Image& reference, std::ostringstream& csv) {
    struct Variant {
        const char* name;
        void (*apply)(solver::SolverOptions&);
    };
    const Variant variants[] = {
        {"all components", [](solver::SolverOptions&) {}},
        {"no hierarchy", [](solver::SolverOptions& v) { v.use_tree = false; }},
        {"no sidedness cull", [](solver::SolverOptions& v) { v.cull_sidedness = false; }},
        {"no critical-angle cull", [](solver::SolverOptions& v) { v.cull_critical = false; }},
        {"no spindle cull", [](solver::SolverOptions& v) { v.cull_spindle = false; }},
        {"no H-cone cull", [](solver::SolverOptions& v) { v.cull_hcone = false; }},
        {"guaranteed oracle", [](solver::SolverOptions& v) { v.oracle = solver::Oracle::guaranteed; }},
    };
    std::vector<std::pair<std::string, Point>> ablation;
    bool any_cpu = std::find(o.backends.begin(), o.backends.end(), "cpu") != o.backends.end();
    if (o.ablations && any_cpu && !scene.boundaries.empty()) {
        for (const Variant& v : variants) {
            RenderSettings s = ref_settings;
            apply_config(s, "round1");  // the paper's component study is of the point-query solver
            s.spp = o.ablation_spp;
            s.seed = 11;
            v.apply(s.solver);
            s.time_limit = o.curve_seconds;  // "no hierarchy" on large meshes would otherwise run for hours
            RenderResult r = make_renderer(Backend::cpu, scene, s)->render();
            Point p{r.spp, r.seconds, r.seconds > 0 ? double(r.spp) * o.width * o.height / r.seconds : 0,
                    compare_images(r.mean, reference).rel_rmse, 1.0 - mean_ssim(r.mean, reference)};
            ablation.emplace_back(v.name, p);
            csv << stem << ",cpu,walter," << v.name << "," << p.spp << "," << fmt(p.seconds, k_precise) << ","
                << fmt(p.samples_per_second, k_precise) << "," << fmt(p.rel_rmse, k_precise) << ","
                << fmt(p.dssim, k_precise) << "\n";
            std::fprintf(stderr, "  ablation %s: %.3g s for %u spp\n", v.name, p.seconds, p.spp);
        }
    }
    return ablation;
}

/// The log-log plot of every curve; returns whether the SVG (and in `have_png`, the PNG) was written.
bool write_plot(const BenchOptions& o, const std::string& stem, const std::vector<Curve>& curves, double ref_noise,
                bool& have_png) {
    std::vector<PlotCurve> plot;
    for (const Curve& c : curves) {
        if (c.points.empty()) continue;
        PlotCurve pc{c.label, {}, {}};
        for (const Point& p : c.points) pc.x.push_back(p.seconds), pc.y.push_back(p.rel_rmse);
        plot.push_back(pc);
    }
    std::string svg = (fs::path(o.out) / (stem + ".svg")).string(), png = (fs::path(o.out) / (stem + ".png")).string();
    bool have_plot = write_loglog_svg(
        svg, stem + ": relative RMSE against time (" + std::to_string(o.width) + "x" + std::to_string(o.height) + ")",
        "wall time (s)", "relative RMSE", plot, {0.01, 0.05}, ref_noise);
    have_png = have_plot && svg_to_png(svg, png);
    return have_plot;
}

/// The scene's section of summary.md: the curves' table and the ablations.
void write_summary(const BenchOptions& o, std::ostringstream& md, const std::string& stem,
                   const std::string& reference_spp, double ref_noise, const std::vector<Curve>& curves,
                   const std::vector<std::pair<std::string, Point>>& ablation, bool have_plot, bool have_png) {
    md << "## " << stem << "\n\n";
    if (auto it = paper_notes().find(stem); it != paper_notes().end()) md << "Paper: " << it->second << ".\n\n";
    md << "Reference: " << reference_spp << " spp, its own noise " << fmt(100 * ref_noise)
       << "% relative RMSE (the floor under every curve below).\n\n";
    if (have_plot) md << "![" << stem << "](" << (have_png ? stem + ".png" : stem + ".svg") << ")\n\n";
    md << "| backend | method | samples/s | time to 5% | time to 1% | ratio to round-1 walter (time to 5%) | final rel. RMSE | "
          "final rel. RMSE, reference noise removed | final 1-SSIM | device |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|\n";
    // The measured error is the curve's own and the reference's noise together (independent, so their squares
    // add); time-to-X uses the curve's own, sqrt(e² − e_ref²), floored at 1e-6 where the two are equal. Without
    // this a 1% level under the reference's noise would never be reached however long the curve ran.
    auto own_error = [&](double e) { return std::sqrt(std::max(1e-12, e * e - ref_noise * ref_noise)); };
    auto t_of = [&](const Curve& c, double level, CurveReach& reach) {
        std::vector<double> t, e;
        for (const Point& p : c.points) t.push_back(p.seconds), e.push_back(own_error(p.rel_rmse));
        return time_to_error(t, e, level, reach);
    };
    // "~" marks an extrapolation, "> T (stalls)" a curve whose error stopped falling (a biased method).
    auto t_text = [](double t, CurveReach reach) {
        if (reach == CurveReach::stalls) return "not reached, stalls (> " + fmt(t) + " s)";
        return std::string(reach == CurveReach::extrapolated ? "~" : "") + fmt(t) + " s";
    };
    std::map<std::string, double> walter_t5;
    for (const Curve& c : curves)
        if (c.method == Method::walter && c.config == "round1" && !c.points.empty()) {
            CurveReach reach;
            double t = t_of(c, 0.05, reach);
            if (reach == CurveReach::measured || reach == CurveReach::extrapolated) walter_t5[c.backend] = t;
        }
    for (const Curve& c : curves) {
        if (c.points.empty()) {
            md << "| " << c.backend << " | " << method_label(c) << " | – | – | – | – | – | – | – | " << c.note
               << " |\n";
            continue;
        }
        CurveReach r5, r1;
        double t5 = t_of(c, 0.05, r5), t1 = t_of(c, 0.01, r1);
        const Point& last = c.points.back();
        std::string ratio = "–";
        if (walter_t5.count(c.backend) && walter_t5[c.backend] > 0)
            ratio = r5 == CurveReach::stalls ? std::string("never (biased)") : fmt(t5 / walter_t5[c.backend], k_fixed);
        md << "| " << c.backend << " | " << method_label(c) << " | " << fmt(last.samples_per_second) << " | "
           << t_text(t5, r5) << " | " << t_text(t1, r1) << " | " << ratio << " | " << fmt(last.rel_rmse) << " | "
           << fmt(own_error(last.rel_rmse)) << " | " << fmt(last.dssim) << " | " << c.note << " |\n";
    }
    if (!ablation.empty()) {
        md << "\nComponent ablations (CPU walter, " << o.ablation_spp << " spp; time ratio to the default; W09 Pool: "
           << "no hierarchy 32x, guaranteed oracle 2.4x):\n\n| variant | time | ratio | spp done | rel. RMSE |\n|---|---|---|---|---|\n";
        double base = ablation[0].second.seconds / std::max(1u, ablation[0].second.spp);
        for (const auto& [variant, p] : ablation) {
            double per = p.seconds / std::max(1u, p.spp);
            md << "| " << variant << " | " << fmt(p.seconds) << " s | " << fmt(base > 0 ? per / base : 0, k_fixed)
               << " | " << p.spp << " | " << fmt(p.rel_rmse) << " |\n";
        }
    }
    md << "\n";
}

}  // namespace

int run_benchmark(const BenchOptions& o) {
    fs::create_directories(o.out);
    fs::create_directories(fs::path(o.out) / "cache");
    std::ofstream csv_tmp;
    std::ostringstream csv, md;
    csv << "scene,backend,method,variant,spp,seconds,samples_per_second,rel_rmse,one_minus_ssim\n";
    md << "# snell bench\n\n";
    md << "Settings: " << o.width << "x" << o.height << ", reference: CPU walter at " << o.reference_spp
       << " spp; sweeps up to " << o.max_spp << " spp or " << o.curve_seconds << " s per curve; volume samples "
       << o.volume_samples << (o.quick ? "; quick mode" : "") << ".\n";
    md << "Errors: relative RMSE (RMSE over pixel-channels / mean of the reference) and 1 - SSIM of the tone-mapped "
          "images. Time-to-X% is read off each curve's own error, sqrt(e^2 - e_ref^2) with e_ref the reference's noise, "
          "interpolated log-log; marked ~ it is extrapolated with error ~ t^-1/2 beyond the last measured point; a curve "
          "whose error falls slower than t^-0.15 over its last 4x of time is biased and \"stalls\" (never reaches the level).\n\n";

    for (const std::string& name : o.scenes) {
        std::string path = fs::exists(name) ? name : o.assets_dir + "/" + name + ".glb";
        std::string stem = fs::path(path).stem().string();
        std::fprintf(stderr, "bench: %s\n", stem.c_str());
        Scene scene = load_scene(path);
        bool sphere = false;
        for (const Light& l : scene.lights) sphere |= l.radius > 0;

        const RenderSettings ref_settings = reference_settings(o);
        Reference ref = reference_image(o, scene, path, stem, ref_settings);
        const Image& reference = ref.mean;
        const std::vector<Curve> curves = run_sweeps(o, scene, stem, sphere, ref_settings, reference, csv);
        const std::vector<std::pair<std::string, Point>> ablation =
            run_ablations(o, scene, stem, ref_settings, reference, csv);
        bool have_png = false;
        const bool have_plot = write_plot(o, stem, curves, ref.noise, have_png);
        write_summary(o, md, stem, ref.mean.metadata["snell.spp"], ref.noise, curves, ablation, have_plot, have_png);
    }
    write_file_atomic((fs::path(o.out) / "bench.csv").string(), csv.str());
    write_file_atomic((fs::path(o.out) / "summary.md").string(), md.str());
    std::fprintf(stderr, "bench: wrote %s/bench.csv, %s/summary.md and one plot per scene\n", o.out.c_str(),
                 o.out.c_str());
    return 0;
}

}  // namespace snell::app