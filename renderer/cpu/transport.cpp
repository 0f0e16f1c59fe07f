// One eye sample of transport.md on the CPU. The file reads top to bottom as the path: receivers (the three
// methods), medium segments, and the eye chain that ties them together, with its thin panes; the light end (light
// points, visibility, direct light outside media) is light_paths.h.
#include "cpu/transport.h"

#include "core/math.h"
#include "core/optics.h"
#include "core/phase.h"
#include "core/sampling.h"
#include "cpu/light_paths.h"
#include "cpu/thin_pane.h"

#include <algorithm>
#include <cmath>

namespace snell::cpu {

namespace {

using glm::dvec3;

dvec3 exp3(const dvec3& v) { return {std::exp(v.x), std::exp(v.y), std::exp(v.z)}; }

// --- receivers inside a medium --------------------------------------------------------------------------------

/// What a receiver does with the light arriving along propagation direction w (towards the receiver):
/// phase function for a volume receiver, albedo/π·cos for a surface receiver.
struct Receiver {
    dvec3 position{0.0};
    bool surface = false;
    dvec3 towards_camera{0.0};  ///< volume: −d (propagation direction of the light leaving to the camera)
    dvec3 normal{0.0};          ///< surface: unit normal facing the eye ray
    dvec3 albedo{0.0};
    double g = 0.0;

    dvec3 response(const dvec3& w) const {
        if (surface) return albedo * (k_inv_pi * std::max(0.0, -glm::dot(normal, w)));
        return dvec3(hg_phase(glm::dot(w, towards_camera), g));
    }
};

/// The radiance one walter connection brings to a receiver (before the segment's Tr·σ_s): the receiver's response,
/// both visibility tests, Fresnel, the effective distance and the attenuation over the inner leg.
dvec3 connection_radiance(const TransportContext& c, uint32_t medium, const Receiver& r, const LightPoint& lp,
                          const solver::Connection& k, RenderStats& stats) {
    const Medium& m = c.scene->media[medium];
    dvec3 f = r.response(k.w_v);
    if (f.x == 0 && f.y == 0 && f.z == 0) return dvec3(0.0);
    if (c.inner_visibility[medium] && !segment_clear(c, r.position, k.p)) return dvec3(0.0);
    const double outer = light_visibility(c, k.p + c.ray_eps * k.n_g, lp);  // the panes' t·(1 − F) on P→L
    if (outer == 0.0) return dvec3(0.0);
    ++stats.connections_visible;
    const double eta = m.eta();
    dvec3 irradiance = outer * k.transmittance * eta * eta * intensity_towards(lp, k.p) / k.D;
    return f * irradiance * exp3(-m.sigma_t() * k.d_v);
}

/// walter: every refraction connection to each light (the solver), with both visibility tests.
dvec3 receive_walter(const TransportContext& c, uint32_t medium, const Receiver& r, Rng& rng, Scratch& scratch,
                     RenderStats& stats) {
    const solver::BoundaryMesh& mesh = c.meshes[medium];
    dvec3 sum(0.0);
    for (const Light& light : c.scene->lights) {
        LightPoint lp = sample_light(light, mesh.bound_center, mesh.bound_radius, rng);
        ++stats.receivers;
        // A spot's cone culls what it cannot reach: the roots left out have falloff 0, so the sum is the same.
        // (integrate_segment cannot: its roots are followed along the segment, on into the cone.)
        const solver::SpotCone cone{light.direction, light.outer_cone};
        solver::find_connections(mesh, r.position, lp.y, c.settings.solver, scratch.connections, stats.solver,
                                 lp.at_infinity, lp.spot && c.settings.solver.cull_spot ? &cone : nullptr);
        stats.connections += scratch.connections.size();
        for (const solver::Connection& k : scratch.connections) sum += connection_radiance(c, medium, r, lp, k, stats);
    }
    return sum;
}

/// naive: a straight shadow ray to the light with the boundary treated as transparent; attenuation over the part
/// inside the medium, no Fresnel, and the η² radiance bookkeeping so an index-matched boundary is exact.
dvec3 receive_naive(const TransportContext& c, uint32_t medium, const Receiver& r, Rng& rng, RenderStats& stats) {
    const Medium& m = c.scene->media[medium];
    const solver::BoundaryMesh& mesh = c.meshes[medium];
    dvec3 sum(0.0);
    for (const Light& light : c.scene->lights) {
        LightPoint lp = sample_light(light, mesh.bound_center, mesh.bound_radius, rng);
        ++stats.receivers;
        // A light at infinity: the ray along ω_L, no 1/dist² (the beam's irradiance arrives undiminished).
        dvec3 to_l = lp.y - r.position;
        double dist = lp.at_infinity ? 1e30 : glm::length(to_l);
        dvec3 dir = lp.at_infinity ? lp.y : to_l / dist;
        // Walk the segment: opaque hits block, a thin pane passes t·(1 − F); the first boundary crossing ends the
        // in-medium part.
        double t = c.ray_eps, inside_len = -1, passed = 1.0;
        bool blocked = false;
        for (int guard = 0; guard < 64; ++guard) {
            Hit h = c.embree->intersect(r.position, dir, t, dist - c.ray_eps);
            if (!h.hit) break;
            if (c.scene->is_pane(h.triangle)) {
                const Material& pane = c.scene->materials[c.scene->triangle_material[h.triangle]];
                const dvec3& ng = c.geometric_normal[h.triangle];
                passed *= pane_split(glm::dot(dir, interpolated_normal(*c.scene, h.triangle, h.u, h.v, ng)), pane.ior,
                                     pane.transmission)
                              .pass;
            } else if (!c.scene->is_boundary(h.triangle)) {
                blocked = true;
                break;
            } else if (inside_len < 0) {
                inside_len = h.t;
            }
            t = h.t + c.ray_eps;
        }
        if (blocked || passed == 0.0) continue;
        if (inside_len < 0) inside_len = dist;
        double eta = m.eta();
        dvec3 f = passed * r.response(-dir);
        if (lp.at_infinity) sum += f * eta * eta * intensity_towards(lp, r.position) * exp3(-m.sigma_t() * inside_len);
        else sum += f * eta * eta * intensity_towards(lp, r.position) / (dist * dist) * exp3(-m.sigma_t() * inside_len);
    }
    return sum;
}

/// pathtrace: sample the incoming direction by the phase function (volume) or cosine (surface), trace to the
/// boundary, transmit with Fresnel weight T and the η² radiance factor, and add the emission of a sphere light hit
/// unoccluded. Unbiased for exactly the walter path space.
dvec3 receive_pathtrace(const TransportContext& c, uint32_t medium, const Receiver& r, Rng& rng, RenderStats& stats) {
    const Medium& m = c.scene->media[medium];
    ++stats.receivers;
    double u0 = rng.next_double(), u1 = rng.next_double();
    dvec3 back;    // from the receiver towards where the light comes from
    dvec3 weight;  // response / pdf
    if (r.surface) {
        back = sample_cosine_hemisphere(r.normal, u0, u1);
        weight = r.albedo;  // (ρ/π)·cos / (cos/π)
    } else {
        back = -hg_sample(r.towards_camera, r.g, u0, u1);  // light propagation direction w = −back
        weight = dvec3(1.0);                               // phase / pdf
    }
    Hit h = c.embree->intersect(r.position, back, c.ray_eps, 1e30);
    if (!h.hit || !c.scene->is_boundary(h.triangle) || c.scene->triangle_medium[h.triangle] != medium)
        return dvec3(0.0);
    dvec3 p = r.position + h.t * back;
    const dvec3& ng = c.geometric_normal[h.triangle];
    dvec3 ns = interpolated_normal(*c.scene, h.triangle, h.u, h.v, ng);
    if (!(glm::dot(back, ng) > 0) || !(glm::dot(back, ns) > 0)) return dvec3(0.0);  // must leave through the boundary
    double eta = m.eta(), cos_t = 0;
    double F = fresnel_dielectric(glm::dot(back, ns), eta, 1.0, cos_t);
    if (F >= 1.0) return dvec3(0.0);
    dvec3 out = refract_direction(back, -ns, eta, 1.0, cos_t);
    if (!(glm::dot(out, ng) > 0)) return dvec3(0.0);
    // The nearest sphere light along the outgoing ray, unoccluded.
    dvec3 origin = p + c.ray_eps * ng;
    double best = 1e300;
    const Light* hit_light = nullptr;
    for (const Light& l : c.scene->lights)
        if (l.radius > 0) {
            double t = ray_sphere(origin, out, l.position, l.radius);
            if (t > 0 && t < best) best = t, hit_light = &l;
        }
    if (!hit_light) return dvec3(0.0);
    const double outer = visibility(c, origin, out, c.ray_eps, best);  // the panes' t·(1 − F) on the way to the light
    if (outer == 0.0) return dvec3(0.0);
    return outer * weight * (1.0 - F) * eta * eta * sphere_radiance(*hit_light) * exp3(-m.sigma_t() * h.t);
}

dvec3 receive(const TransportContext& c, uint32_t medium, const Receiver& r, Rng& rng, Scratch& scratch,
              RenderStats& stats) {
    switch (c.settings.method) {
    case Method::walter: return receive_walter(c, medium, r, rng, scratch, stats);
    case Method::naive: return receive_naive(c, medium, r, rng, stats);
    case Method::pathtrace: return receive_pathtrace(c, medium, r, rng, stats);
    }
    return dvec3(0.0);
}

// --- medium segments ------------------------------------------------------------------------------------------

/// The distance pdf of a medium segment's anchors: proportional to the transmittance of the mean σ_t (uniform when
/// the segment is optically thin), with its CDF for the probability that an anchor lands on a piece.
struct DistancePdf {
    double s_out = 0, sbar = 0, norm = 0;
    bool uniform = true;

    DistancePdf(double segment, double sigma_bar) : s_out(segment), sbar(sigma_bar) {
        uniform = sbar * s_out < 1e-4;
        norm = uniform ? 0.0 : -std::expm1(-sbar * s_out);  // 1 − e^{−σ̄ s_out}
    }
    double sample(double xi) const { return uniform ? xi * s_out : -std::log1p(-xi * norm) / sbar; }
    double pdf(double s) const { return uniform ? 1.0 / s_out : sbar * std::exp(-sbar * s) / norm; }
    double cdf(double s) const {
        s = std::clamp(s, 0.0, s_out);
        return uniform ? s / s_out : -std::expm1(-sbar * s) / norm;
    }
};

double luminance(const dvec3& v) { return (v.x + v.y + v.z) / 3.0; }

/// The random stream of stratum (anchor) k of the eye sample's medium segment `segment`, and the one of light li's
/// point there: keyed exactly as the Vulkan twin keys them (stratum_distance and integrate_segment in
/// shaders/lib/transport.glsl), so a segment's samples start at dimension 0 of their own stream, on the same Sobol
/// pairs whatever the path drew before it. (Continuing the path's stream here, as before, put them on pairs that
/// depended on the path: a split, which draws no Fresnel dimension, shifted them, and the CPU was 2.6× noisier than
/// Vulkan on the index-matched box: docs/volume_estimator.md "--sampler sobol".)
Rng stratum_stream(const Rng& path, uint32_t segment, uint32_t k) {
    return Rng(path.pixel, path.sample, pcg4d(glm::uvec4(segment, k, path.seed, 0x5e11u)).x, path.sampler);
}
Rng light_stream(const Rng& path, uint32_t segment, uint32_t li) {
    return Rng(path.pixel, path.sample, pcg4d(glm::uvec4(segment, li, path.seed, 0x1197u)).x, path.sampler);
}

/// integrate (docs/volume_estimator.md): `anchors` stratified anchors per segment share one light point per
/// light; every root found at an anchor is followed along the segment to the ends of its piece, unless it lies on
/// a piece already followed, and each distinct piece X adds its ∫ Tr·σ_s·c dt over P(some anchor lands on X)
/// (Horvitz–Thompson): unbiased, a piece longer than a stratum is found with probability 1 (no noise from which
/// pieces cover the anchor), and a fold's |t − t_f|^(−1/2) is integrated instead of sampled.
dvec3 integrate_segment(const TransportContext& c, uint32_t medium, const dvec3& origin, const dvec3& d,
                        const DistancePdf& pdf, const Rng& path, uint32_t segment, Scratch& scratch,
                        RenderStats& stats) {
    const Medium& m = c.scene->media[medium];
    const solver::BoundaryMesh& mesh = c.meshes[medium];
    const dvec3 sigma_t = m.sigma_t();
    const uint32_t n = std::max(1u, c.settings.anchors);
    solver::ReceiverLine line;
    line.origin = origin, line.dir = d;
    line.t_lo = c.ray_eps, line.t_hi = std::max(c.ray_eps, pdf.s_out - c.ray_eps);  // receivers ε_len inside (§10)
    line.l_at_infinity = false;
    double anchor[64];
    for (uint32_t k = 0; k < n && k < 64; ++k) {
        Rng stream = stratum_stream(path, segment, k);
        anchor[k] = std::clamp(pdf.sample((k + stream.next_double()) / n), line.t_lo, line.t_hi);
    }
    Receiver r;
    r.towards_camera = -d;
    r.g = m.g;
    // The curve search's short pieces need their ends resolved finer (k_curve_search_vanish_resolution).
    solver::TraceOptions trace = scratch.trace;
    if (c.settings.curve_search) trace.vanish_resolution = solver::k_curve_search_vanish_resolution;
    dvec3 sum(0.0);
    for (uint32_t li = 0; li < c.scene->lights.size(); ++li) {
        const Light& light = c.scene->lights[li];
        Rng light_rng = light_stream(path, segment, li);
        LightPoint lp = sample_light(light, mesh.bound_center, mesh.bound_radius, light_rng);
        line.l_at_infinity = lp.at_infinity;
        std::vector<solver::TracedPiece>& found = scratch.found;
        found.clear();
        // What a piece integrates, at one of its nodes: Tr(0, t)·σ_s·L_ss(V(t)) of that node's root.
        auto node_value = [&](const solver::PieceNode& node) {
            r.position = line.at(node.t);
            return exp3(-sigma_t * node.t) * m.sigma_s * connection_radiance(c, medium, r, lp, node.c, stats);
        };
        auto integrate_half = [&](const solver::HalfPiece& half) {
            scratch.t.clear(), scratch.value.clear();
            for (const solver::PieceNode& node : half.nodes)
                scratch.t.push_back(node.t), scratch.value.push_back(node_value(node));
            solver::HalfIntegral h;
            h.value = solver::integrate_half_piece_corrected(scratch.t, scratch.value, half.t_end, half.end, &h.error,
                                                             sigma_t);
            return h;
        };
        // With the curve search, a root just past a traced end is on that piece too (ends are resolved to
        // vanish_resolution of the segment; ten of those).
        const double slack = c.settings.curve_search ? 10 * trace.vanish_resolution * (line.t_hi - line.t_lo) : 0.0;
        auto known = [&](double t, const solver::Connection& root, int sign) {
            for (const solver::TracedPiece& x : found)
                if (solver::on_piece(mesh, x, t, root, sign, slack)) return true;
            return false;
        };
        // The curve search's pieces first: found whatever the anchors (and with the fold partners of their ends), so
        // each is credited with P = 1 and the anchors skip it (their roots on it are looked up like those on pieces
        // an earlier anchor followed).
        if (c.settings.curve_search) {
            solver::find_curve_seeds(mesh, line, lp.y, scratch.curve_seeds, stats.solver);
            const solver::CurvePieces searched =
                solver::trace_curve_pieces(mesh, line, lp.y, c.settings.solver, trace, scratch.curve_seeds, slack,
                                           node_value, sigma_t, found, stats.solver);
            sum += searched.value;
            stats.piece_integral += luminance(searched.value);
            stats.piece_error += luminance(searched.error);
        }
        for (uint32_t k = 0; k < n && k < 64; ++k) {
            const double s = anchor[k];
            ++stats.receivers;
            r.position = line.at(s);
            solver::find_connections(mesh, r.position, lp.y, c.settings.solver, scratch.connections, stats.solver,
                                     lp.at_infinity);
            stats.connections += scratch.connections.size();
            const std::vector<solver::Connection> roots = scratch.connections;  // tracing reuses the scratch
            for (const solver::Connection& root : roots) {
                const int sign = solver::branch_sign(mesh, root, r.position, lp.y, lp.at_infinity);
                if (known(s, root, sign)) {
                    ++stats.solver.pieces_shared;
                    continue;
                }
                // The root's chain: its piece and, through every fold where a piece of the chain vanishes, the piece of
                // the other root born there. The chain is found when an anchor lands anywhere on its t-range, so a
                // short piece between two folds (the middle branch near a cusp) is credited with the chain's
                // probability, not its own ∝ its length.
                const solver::FoldChain chain =
                    solver::trace_fold_chain(mesh, line, lp.y, s, root, sign, c.settings.solver, trace,
                                             c.settings.fold_chains, found, scratch.half, integrate_half, stats.solver);
                const dvec3 piece = chain.value, error = chain.error;
                const double t_min = chain.t_min, t_max = chain.t_max;
                // P(at least one anchor lands on [t_min, t_max]): anchor j is uniform on its stratum of the CDF.
                const double u0 = pdf.cdf(t_min), u1 = pdf.cdf(t_max);
                double miss = 1.0;
                for (uint32_t j = 0; j < n; ++j) {
                    double lo = std::max(u0, double(j) / n), hi = std::min(u1, double(j + 1) / n);
                    miss *= 1.0 - std::clamp((hi - lo) * n, 0.0, 1.0);
                }
                const double p_found = 1.0 - miss;
                stats.piece_integral += luminance(piece);
                stats.piece_error += luminance(error);
                if (p_found > 1e-12) {
                    // Richardson-corrected (without it the convex fold integrand biased the bumpy sphere's mean
                    // by +1.8% at 32², 64 spp; +0.4%, within noise, with it).
                    sum += piece / p_found;
                } else {
                    // A piece narrower than rounding: the point estimate, which is what the piece integral tends to.
                    r.position = line.at(s);
                    sum += exp3(-sigma_t * s) * m.sigma_s * connection_radiance(c, medium, r, lp, root, stats) /
                           (pdf.pdf(s) * n);
                }
            }
        }
    }
    return sum;
}

/// ∫₀^s_out Tr(0,s)·σ_s·L_ss(V(s), −d) ds: walter's `integrate` follows the pieces of `anchors` anchors
/// (integrate_segment); otherwise (walter's `sample`, naive, pathtrace) `volume_samples` stratified samples
/// distributed by DistancePdf, each anchor's value divided by its pdf.
dvec3 medium_segment(const TransportContext& c, uint32_t medium, const dvec3& origin, const dvec3& d, double s_out,
                     Rng& rng, Scratch& scratch, RenderStats& stats) {
    const uint32_t segment = scratch.segment++;  // counted as the Vulkan twin counts them (each call, in path order)
    const Medium& m = c.scene->media[medium];
    if (m.sigma_s.x <= 0 && m.sigma_s.y <= 0 && m.sigma_s.z <= 0) return dvec3(0.0);
    const dvec3 sigma_t = m.sigma_t();
    const DistancePdf pdf(s_out, (sigma_t.x + sigma_t.y + sigma_t.z) / 3.0);
    if (c.settings.method == Method::walter && c.settings.volume_estimator == VolumeEstimator::integrate)
        return integrate_segment(c, medium, origin, d, pdf, rng, segment, scratch, stats);
    const uint32_t n = std::max(1u, c.settings.volume_samples);
    dvec3 sum(0.0);
    for (uint32_t k = 0; k < n; ++k) {
        Rng stream = stratum_stream(rng, segment, k);
        double xi = (k + stream.next_double()) / n;
        double s = pdf.sample(xi);
        const double p = pdf.pdf(s);
        s = std::clamp(s, c.ray_eps, std::max(c.ray_eps, s_out - c.ray_eps));  // receivers at least ε_len inside (§10)
        Receiver r;
        r.position = origin + s * d;
        r.towards_camera = -d;
        r.g = m.g;
        dvec3 l_ss = receive(c, medium, r, stream, scratch, stats);
        sum += exp3(-sigma_t * s) * m.sigma_s * l_ss / (p * n);
    }
    return sum;
}

}  // namespace

// --- the eye chain --------------------------------------------------------------------------------------------

namespace {

/// Where an eye path stands: its ray, what it has gathered so far, the medium it is in and its specular depth.
struct PathState {
    dvec3 pos{0.0}, dir{0.0}, throughput{1.0};
    uint32_t inside = k_no_medium;
    double tnear = 0.0;
    uint32_t depth = 0;
};

dvec3 trace_chain(const TransportContext& c, Rng& rng, PathState st, Scratch& scratch, RenderStats& stats);

/// The eye path `st` meets a thin pane at x (hit h): the pane's diffuse base, (1 − t)(1 − F) of a Lambertian surface of
/// its albedo, is lit directly into `radiance`; then, below the maximum depth, the mirror branch (weight F) and the
/// straight pass-through (weight t·(1 − F), no refraction, the same medium) go on — both while depth < split_depth
/// (traced here), else one chosen with probability F / (F + t(1 − F)) and weighted by F + t(1 − F). F is taken on the
/// shading normal, as at medium boundaries. Returns true when `st` has become the chosen branch, false when the path
/// ends here. Panes are outside every medium (the loader refuses others), so the diffuse base has direct light only.
bool pane_event(const TransportContext& c, Rng& rng, PathState& st, const Hit& h, Scratch& scratch, RenderStats& stats,
                dvec3& radiance) {
    const Scene& s = *c.scene;
    const Material& pane = s.materials[s.triangle_material[h.triangle]];
    const dvec3 x = st.pos + h.t * st.dir;
    const dvec3& ng = c.geometric_normal[h.triangle];
    const bool front = glm::dot(st.dir, ng) < 0;
    const dvec3 ng_face = front ? ng : -ng;  // facing the incoming ray
    dvec3 ns = interpolated_normal(s, h.triangle, h.u, h.v, ng);
    const dvec3 n_face = front ? ns : -ns;
    const double cos_i = -glm::dot(st.dir, n_face);
    if (!(cos_i > 0)) {
        ++stats.shading_kills;
        return false;
    }
    const PaneSplit<double> split = pane_split(cos_i, pane.ior, pane.transmission);
    if (split.diffuse > 0 && st.inside == k_no_medium)
        radiance +=
            st.throughput * split.diffuse * direct_outside(c, x + c.ray_eps * ng_face, n_face, dvec3(pane.albedo), rng);
    if (st.depth == c.settings.max_specular_depth) return false;
    // One branch: the mirror (false when a shading normal sends it through the pane) or the pass-through.
    auto branch = [&](bool reflect, PathState& next) {
        const dvec3 d = reflect ? reflect_direction(st.dir, n_face) : st.dir;
        const double side = glm::dot(d, ng);
        if (reflect && (front ? side <= 0 : side >= 0)) return false;
        next = st;
        next.dir = d;
        next.pos = x + (side > 0 ? c.ray_eps : -c.ray_eps) * ng;
        next.tnear = 0.0;
        next.depth = st.depth + 1;
        return true;
    };
    const double go_on = split.reflect + split.pass;
    if (!(go_on > 0)) return false;
    if (st.depth < c.settings.split_depth && split.reflect > 0 && split.pass > 0) {
        // Pass-through first, the Vulkan twin's order (its reflected branch waits on the pending stack): the medium
        // segments are then numbered alike, and their streams (stratum_stream) keyed alike.
        for (bool reflect : {false, true}) {
            PathState next;
            if (!branch(reflect, next)) {
                ++stats.shading_kills;
                continue;
            }
            next.throughput *= reflect ? split.reflect : split.pass;
            radiance += trace_chain(c, rng, next, scratch, stats);
        }
        return false;
    }
    const bool reflect = rng.next_double() * go_on < split.reflect;
    PathState next;
    if (!branch(reflect, next)) {
        ++stats.shading_kills;
        return false;
    }
    next.throughput *= go_on;
    st = next;
    return true;
}

/// The eye chain from `st` on: medium segments, receivers, at each boundary a Fresnel choice — or, while
/// depth < split_depth, both branches weighted by F and 1 − F (no noise from that choice, at the cost of a path) —
/// and at each thin pane its own split (pane_event).
dvec3 trace_chain(const TransportContext& c, Rng& rng, PathState st, Scratch& scratch, RenderStats& stats) {
    const Scene& s = *c.scene;
    dvec3 radiance(0.0);
    for (; st.depth <= c.settings.max_specular_depth; ++st.depth) {
        Hit h = c.embree->intersect(st.pos, st.dir, st.tnear, 1e30);
        st.tnear = c.ray_eps;
        if (st.inside != k_no_medium) {
            if (!h.hit) {  // a closed boundary always bounds the segment: a leak through a crack
                ++stats.path_leaks;
                break;
            }
            radiance += st.throughput * medium_segment(c, st.inside, st.pos, st.dir, h.t, rng, scratch, stats);
            st.throughput *= exp3(-s.media[st.inside].sigma_t() * h.t);
        }
        if (!h.hit) break;
        if (s.is_pane(h.triangle)) {
            if (!pane_event(c, rng, st, h, scratch, stats, radiance)) break;
            --st.depth;  // the loop's increment
            continue;
        }
        dvec3 x = st.pos + h.t * st.dir;
        const dvec3& ng = c.geometric_normal[h.triangle];
        if (!s.is_boundary(h.triangle)) {
            // Opaque Lambertian: a surface receiver inside a medium, ordinary direct light outside. Then the path ends.
            dvec3 n_face = glm::dot(st.dir, ng) < 0 ? ng : -ng;
            dvec3 n = interpolated_normal(s, h.triangle, h.u, h.v, n_face);
            if (glm::dot(n, n_face) < 0) n = -n;
            dvec3 albedo(s.materials[s.triangle_material[h.triangle]].albedo);
            dvec3 at = x + c.ray_eps * n_face;
            if (st.inside != k_no_medium) {
                Receiver r;
                r.position = at;
                r.surface = true;
                r.normal = n;
                r.albedo = albedo;
                radiance += st.throughput * receive(c, st.inside, r, rng, scratch, stats);
            } else {
                radiance += st.throughput * direct_outside(c, at, n, albedo, rng);
            }
            break;
        }
        if (st.depth == c.settings.max_specular_depth) break;
        // Boundary: reflect or refract with probability equal to the Fresnel weight (the path weight stays 1).
        uint32_t medium = s.triangle_medium[h.triangle];
        bool entering = glm::dot(st.dir, ng) < 0;
        if ((entering && st.inside != k_no_medium) || (!entering && st.inside != medium)) {
            ++stats.path_leaks;
            break;
        }
        double eta = s.media[medium].eta();
        double n_i = entering ? 1.0 : eta, n_t = entering ? eta : 1.0;
        dvec3 ns = interpolated_normal(s, h.triangle, h.u, h.v, ng);
        dvec3 n_face = entering ? ns : -ns;  // facing the incoming ray
        double cos_i = -glm::dot(st.dir, n_face);
        if (!(cos_i > 0)) {
            ++stats.shading_kills;
            break;
        }
        double cos_t = 0;
        double F = fresnel_dielectric(cos_i, n_i, n_t, cos_t);
        // The path after the boundary for one branch; false when a shading normal sends it the wrong way.
        auto branch = [&](bool reflect, PathState& next) {
            dvec3 d = reflect ? reflect_direction(st.dir, n_face) : refract_direction(st.dir, n_face, n_i, n_t, cos_t);
            // With shading normals the new direction must still be on the geometrically right side.
            double side = glm::dot(d, ng);
            bool stays_outside_side = entering ? side > 0 : side < 0;
            if (reflect != stays_outside_side) return false;
            next = st;
            if (!reflect) {
                // Radiance over n² is invariant: light crossing from the n_t side to the n_i side scales by (n_i/n_t)².
                next.throughput *= (n_i / n_t) * (n_i / n_t);
                next.inside = entering ? medium : k_no_medium;
            }
            next.dir = d;
            next.pos = x + (side > 0 ? c.ray_eps : -c.ray_eps) * ng;
            next.tnear = 0.0;
            next.depth = st.depth + 1;
            return true;
        };
        if (st.depth < c.settings.split_depth && F > 0 && F < 1) {
            // Transmission first, the Vulkan twin's order (its reflected branch waits on the pending stack, popped
            // last in first out, which is this recursion's order): the medium segments are numbered alike.
            for (bool reflect : {false, true}) {
                PathState next;
                if (!branch(reflect, next)) {
                    ++stats.shading_kills;
                    continue;
                }
                next.throughput *= reflect ? F : 1.0 - F;
                radiance += trace_chain(c, rng, next, scratch, stats);
            }
            break;
        }
        const bool reflect = rng.next_double() < F;
        PathState next;
        if (!branch(reflect, next)) {
            ++stats.shading_kills;
            break;
        }
        st = next;
        --st.depth;  // the loop's increment
    }
    return radiance;
}

}  // namespace

dvec3 trace_eye_sample(const TransportContext& c, Rng& rng, double fx, double fy, double aspect, Scratch& scratch,
                       RenderStats& stats) {
    const Scene& s = *c.scene;
    ++stats.eye_samples;
    PathState st;
    st.pos = s.camera.position;
    st.dir = s.camera.ray_direction(fx, fy, aspect);
    st.tnear = s.camera.znear;
    scratch.segment = 0;
    return trace_chain(c, rng, st, scratch, stats);
}

}  // namespace snell::cpu
