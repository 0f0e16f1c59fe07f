// One eye sample of transport.md on the GPU: GLSL twin of renderer/cpu/transport.cpp, in float32. Reads like the
// CPU file: light points, receivers (walter / naive / pathtrace by specialization constant), medium segments with
// stratified distance samples or walter's `integrate` over pieces of roots (a chunk of strata or anchors per
// dispatch), opaque surfaces, and the eye chain with its medium boundaries and thin panes (lib/thin_pane.glsl:
// visibility rays through panes).
// The including shader provides the buffers, g_loop, loop_budget_left(), the k_* specialization constants and
// find_connections() (lib/solver/connect.glsl).
#ifndef SNELL_TRANSPORT_GLSL
#define SNELL_TRANSPORT_GLSL

// --- lights -----------------------------------------------------------------------------------------------------

struct LightPoint {
    vec3 y;           ///< the point; for a light at infinity the unit ω_L towards it
    vec3 n;
    vec3 weight;      ///< point, spot: I; sphere: L_e / pdf_A (times max(0, n·unit(P − y)) per root); directional: E
    bool sphere;
    bool at_infinity;
    bool spot;        ///< the spot falloff applies to the direction P − y of each root
    vec3 spot_axis;   ///< spot: unit direction of travel
    vec2 spot_cone;   ///< spot: the falloff's scale and offset (GpuLight::spot_cone)
    vec2 spot_limit;  ///< spot: cos and sin of the cone cull's limit θ_outer + slack (GpuLight::spot_cone.zw)
};

/// KHR_lights_punctual's spot falloff for the unit direction w in which light leaves the light (snell::spot_falloff).
float spot_falloff(vec3 axis, vec2 scale_offset, vec3 w) {
    float a = clamp(dot(axis, w) * scale_offset.x + scale_offset.y, 0.0, 1.0);
    return a * a;
}

vec3 sphere_radiance(GpuLight l) { return l.intensity.xyz / (SNELL_PI * l.position_radius.w * l.position_radius.w); }

/// §9.7: for sphere lights, uniform in area over the cap visible from the medium's bounding sphere.
LightPoint sample_light(GpuLight l, vec4 bound, inout Rng rng) {
    LightPoint p;
    float u0 = rng_next(rng), u1 = rng_next(rng);
    p.sphere = false;
    p.n = vec3(0.0);
    p.y = l.position_radius.xyz;  // ω_L for a directional light
    p.weight = l.intensity.xyz;
    uint kind = uint(l.direction_kind.w);
    p.at_infinity = kind == SNELL_LIGHT_DIRECTIONAL;
    p.spot = kind == SNELL_LIGHT_SPOT;
    p.spot_axis = l.direction_kind.xyz;
    p.spot_cone = l.spot_cone.xy;
    p.spot_limit = l.spot_cone.zw;
    float radius = l.position_radius.w;
    if (!k_sphere_lights || !(radius > 0.0)) return p;
    vec3 to_b = bound.xyz - p.y;
    float b = length(to_b);
    float c0 = b > 0.0 ? max(-1.0, (radius - bound.w) / b) : -1.0;
    vec3 axis = b > 0.0 ? to_b / b : vec3(0, 0, 1);
    p.n = sample_uniform_cap(axis, c0, u0, u1);
    p.y = l.position_radius.xyz + radius * p.n;
    float pdf_area = 1.0 / (2.0 * SNELL_PI * radius * radius * (1.0 - c0));
    p.weight = sphere_radiance(l) / pdf_area;
    p.sphere = true;
    return p;
}

/// Intensity towards the boundary point P of one root: a sphere's cosine and a spot's falloff face P, not V.
vec3 intensity_towards(LightPoint lp, vec3 p) {
    if (lp.spot) return lp.weight * spot_falloff(lp.spot_axis, lp.spot_cone, normalize(p - lp.y));
    if (!lp.sphere) return lp.weight;
    return lp.weight * max(0.0, dot(lp.n, normalize(p - lp.y)));
}

float ray_sphere(vec3 o, vec3 d, vec3 c, float r) {
    vec3 oc = o - c;
    float b = dot(oc, d), cc = dot(oc, oc) - r * r;
    float disc = b * b - cc;
    if (disc < 0.0) return -1.0;
    float s = sqrt(disc);
    float t = -b - s;
    if (t > 0.0) return t;
    t = -b + s;
    return t > 0.0 ? t : -1.0;
}

vec3 geometric_normal(uint tri) { return normalize(cross(scene_tris[tri].e1.xyz, scene_tris[tri].e2.xyz)); }

vec3 interpolated_normal(uint tri, float u, float v, vec3 fallback) {
    GpuTriangleNormals n = scene_normals[tri];
    vec3 s = (1.0 - u - v) * n.n0.xyz + u * n.n1.xyz + v * n.n2.xyz;
    float len = length(s);
    return len > 0.0 ? s / len : fallback;
}

#include "lib/thin_pane.glsl"

// --- receivers inside a medium ----------------------------------------------------------------------------------

struct Receiver {
    vec3 position;
    bool surface;
    vec3 towards_camera;  ///< volume: −d
    vec3 normal;          ///< surface: facing the eye ray
    vec3 albedo;
    float g;
};

vec3 receiver_response(Receiver r, vec3 w) {
    if (r.surface) return r.albedo * (max(0.0, -dot(r.normal, w)) / SNELL_PI);
    return vec3(hg_phase(dot(w, r.towards_camera), r.g));
}

vec3 exp3(vec3 v) { return exp(v); }

uint g_receivers = 0u;
uint g_visible = 0u;

/// What one connection carries to receiver r: its response times the irradiance through the boundary, when the
/// legs V→P (non-convex boundaries, occluders) and P→light are clear (0 otherwise).
vec3 connection_radiance(uint medium, Receiver r, LightPoint lp, Connection c) {
    GpuMedium m = media[medium];
    float eta = m.sigma_a_eta.w;
    vec3 sigma_t = m.sigma_s_g.xyz + m.sigma_a_eta.xyz;
    vec3 f = receiver_response(r, c.w_v);
    if (f.x == 0.0 && f.y == 0.0 && f.z == 0.0) return vec3(0.0);
    if (k_inner_visibility && (m.range.w & SNELL_MEDIUM_INNER_VISIBILITY) != 0u &&
        !segment_clear(r.position, c.p, frame.options.z))
        return vec3(0.0);
    // The panes' t·(1 − F) on P→L.
    float outer = visibility_towards(c.p + frame.options.z * c.n_g, lp.y, lp.at_infinity, frame.options.z);
    if (outer == 0.0) return vec3(0.0);
    g_visible++;
    vec3 irradiance = outer * c.transmittance * eta * eta * intensity_towards(lp, c.p) / c.D;
    return f * irradiance * exp3(-sigma_t * c.d_v);
}

/// Loop sites of connection_radiance: segment_clear's bvh_trace (two loops) and visibility_towards.
const uint k_loop_sites_connection_radiance = 2u + k_loop_sites_visibility;

vec3 receive_walter(uint medium, Receiver r, inout Rng rng) {
    GpuMedium m = media[medium];
    vec3 sum = vec3(0.0);
    for (uint li = 0u; li < frame.size.z; ++li) {
        // One pass of every loop inside find_connections is charged by lavapipe even when untaken (solver_types.glsl).
        loop_count(1u + k_loop_sites_find_connections);
        LightPoint lp = sample_light(lights[li], m.bound, rng);
        g_receivers++;
        // A spot's cone culls what it cannot reach: the roots left out have falloff 0, so the sum is the same
        // (integrate_segment cannot: its roots are followed along the segment, on into the cone).
        SpotCone cone = SpotCone(lp.spot && frame.options.y > 0.5, lp.spot_axis, lp.spot_limit.x, lp.spot_limit.y);
        uint n = find_connections(medium, r.position, lp.y, frame.options.x, lp.at_infinity, cone);
        for (uint k = 0u; k < n; ++k) {
            loop_count(1u);
            sum += connection_radiance(medium, r, lp, g_connections[k]);
        }
    }
    return sum;
}

vec3 receive_naive(uint medium, Receiver r, inout Rng rng) {
    GpuMedium m = media[medium];
    float eta = m.sigma_a_eta.w;
    vec3 sigma_t = m.sigma_s_g.xyz + m.sigma_a_eta.xyz;
    float eps = frame.options.z;
    vec3 sum = vec3(0.0);
    for (uint li = 0u; li < frame.size.z; ++li) {
        loop_count(1u);
        LightPoint lp = sample_light(lights[li], m.bound, rng);
        g_receivers++;
        // A light at infinity: the ray along ω_L, no 1/dist² (the beam arrives undiminished).
        vec3 to_l = lp.y - r.position;
        float dist = lp.at_infinity ? 1e30 : length(to_l);
        vec3 dir = lp.at_infinity ? lp.y : to_l / dist;
        // Opaque hits block, a thin pane passes t·(1 − F); the first boundary crossing ends the in-medium part.
        float t = eps, inside_len = -1.0, passed = 1.0;
        bool blocked = false;
        for (int guard = 0; guard < 64; ++guard) {
            if (!loop_budget_left()) break;
            loop_count(1u);
            Hit h = bvh_trace(r.position, dir, t, dist - eps, false);
            if (!h.hit) break;
            uint surface = scene_tris[h.tri].info.z;
            if (k_thin_panes && surface == SNELL_SURFACE_PANE) {
                passed *= pane_pass(h.tri, dir, h.u, h.v);
            } else if (surface != SNELL_SURFACE_BOUNDARY) {
                blocked = true;
                break;
            } else if (inside_len < 0.0) {
                inside_len = h.t;
            }
            t = h.t + eps;
        }
        if (blocked || passed == 0.0) continue;
        if (inside_len < 0.0) inside_len = dist;
        vec3 f = passed * receiver_response(r, -dir);
        if (lp.at_infinity) sum += f * eta * eta * lp.weight * exp3(-sigma_t * inside_len);
        else sum += f * eta * eta * intensity_towards(lp, r.position) / (dist * dist) * exp3(-sigma_t * inside_len);
    }
    return sum;
}

vec3 receive_pathtrace(uint medium, Receiver r, inout Rng rng) {
    GpuMedium m = media[medium];
    g_receivers++;
    float u0 = rng_next(rng), u1 = rng_next(rng);
    vec3 back, weight;
    if (r.surface) {
        back = sample_cosine_hemisphere(r.normal, u0, u1);
        weight = r.albedo;
    } else {
        back = -hg_sample(r.towards_camera, r.g, u0, u1);
        weight = vec3(1.0);
    }
    float eps = frame.options.z;
    Hit h = bvh_trace(r.position, back, eps, 1e30, false);
    if (!h.hit || scene_tris[h.tri].info.z != SNELL_SURFACE_BOUNDARY || scene_tris[h.tri].info.y != medium) return vec3(0.0);
    vec3 p = r.position + h.t * back;
    vec3 ng = geometric_normal(h.tri);
    vec3 ns = interpolated_normal(h.tri, h.u, h.v, ng);
    if (!(dot(back, ng) > 0.0) || !(dot(back, ns) > 0.0)) return vec3(0.0);
    float eta = m.sigma_a_eta.w, cos_t = 0.0;
    float F = fresnel_dielectric(dot(back, ns), eta, 1.0, cos_t);
    if (F >= 1.0) return vec3(0.0);
    vec3 dir_out = refract_direction(back, -ns, eta, 1.0, cos_t);
    if (!(dot(dir_out, ng) > 0.0)) return vec3(0.0);
    vec3 origin = p + eps * ng;
    float best = 1e30;
    int hit_light = -1;
    for (uint li = 0u; li < frame.size.z; ++li) {
        loop_count(1u);
        if (!(lights[li].position_radius.w > 0.0)) continue;
        float t = ray_sphere(origin, dir_out, lights[li].position_radius.xyz, lights[li].position_radius.w);
        if (t > 0.0 && t < best) {
            best = t;
            hit_light = int(li);
        }
    }
    if (hit_light < 0) return vec3(0.0);
    float outer = ray_visibility(origin, dir_out, eps, best);  // the panes' t·(1 − F) on the way to the light
    if (outer == 0.0) return vec3(0.0);
    vec3 sigma_t = m.sigma_s_g.xyz + m.sigma_a_eta.xyz;
    return outer * weight * (1.0 - F) * eta * eta * sphere_radiance(lights[hit_light]) * exp3(-sigma_t * h.t);
}

vec3 receive(uint medium, Receiver r, inout Rng rng) {
    if (k_method == SNELL_METHOD_NAIVE) return receive_naive(medium, r, rng);
    if (k_method == SNELL_METHOD_PATHTRACE) return receive_pathtrace(medium, r, rng);
    return receive_walter(medium, r, rng);
}

// --- medium segments --------------------------------------------------------------------------------------------

/// The medium segment that `integrate` is following roots along (piece_node_value's context).
uint g_piece_medium = 0u;
vec3 g_piece_origin = vec3(0.0), g_piece_dir = vec3(0.0, 0.0, 1.0);
LightPoint g_piece_light = LightPoint(vec3(0.0), vec3(0.0), vec3(0.0), false, false, false, vec3(0.0), vec2(0.0), vec2(0.0));

/// The integrand of a piece at its node (t, c): Tr(0, t)·σ_s·(what c carries to the volume receiver at t).
vec3 piece_node_value(float t, Connection c) {
    GpuMedium m = media[g_piece_medium];
    Receiver r;
    r.position = g_piece_origin + t * g_piece_dir;
    r.surface = false;
    r.towards_camera = -g_piece_dir;
    r.normal = vec3(0.0);
    r.albedo = vec3(0.0);
    r.g = m.sigma_s_g.w;
    vec3 sigma_t = m.sigma_s_g.xyz + m.sigma_a_eta.xyz;
    return exp3(-sigma_t * t) * m.sigma_s_g.xyz * connection_radiance(g_piece_medium, r, g_piece_light, c);
}
const uint k_loop_sites_piece_node_value = k_loop_sites_connection_radiance;

#include "lib/solver/root_curve.glsl"

/// The distance pdf of a segment's anchors and samples (the CPU's DistancePdf): proportional to the transmittance
/// of the mean σ_t, uniform when the segment is optically thin.
struct DistancePdf {
    float s_out, sbar, norm;
    bool uniform_s;
};

DistancePdf make_distance_pdf(float s_out, float sbar) {
    bool u = sbar * s_out < 1e-4;
    return DistancePdf(s_out, sbar, u ? 0.0 : 1.0 - exp(-sbar * s_out), u);
}
float distance_sample(DistancePdf d, float xi) { return d.uniform_s ? xi * d.s_out : -log(1.0 - xi * d.norm) / d.sbar; }
float distance_pdf(DistancePdf d, float s) { return d.uniform_s ? 1.0 / d.s_out : d.sbar * exp(-d.sbar * s) / d.norm; }
float distance_cdf(DistancePdf d, float s) {
    s = clamp(s, 0.0, d.s_out);
    return d.uniform_s ? s / d.s_out : (1.0 - exp(-d.sbar * s)) / d.norm;
}

/// The distance of stratum (anchor) k of K of segment `segment`: its own RNG stream keyed on the segment and the
/// stratum, so chunks of one eye sample split the work without changing it.
float stratum_distance(DistancePdf pdf, uint segment, uint k, uint K, uint pixel, uint sample_index, out Rng rng) {
    uint key = pcg4d(uvec4(segment, k, frame.params.x, 0x5e11u)).x;
    rng = rng_make(pixel, sample_index, key);
    float xi = (float(k) + rng_next(rng)) / float(K);
    float eps = frame.options.z;
    return clamp(distance_sample(pdf, xi), eps, max(eps, pdf.s_out - eps));
}

/// This dispatch's share of an anchor's roots (GpuDispatch::work.w): all of them, or with M slots those whose index
/// plus the segment's is ≡ its slot mod M. Every dispatch traces the whole eye chain and finds each anchor's roots
/// (the same ones: the RNG streams are keyed), and follows its share of them, so a heavy sample's pieces are spread
/// over M dispatches, each inside lavapipe's loop budget.
uint dispatch_slots() { return (dispatch.work.w >> SNELL_DISPATCH_SLOTS_SHIFT) & SNELL_DISPATCH_SLOT_MASK; }
uint dispatch_slot() { return (dispatch.work.w >> SNELL_DISPATCH_SLOT_SHIFT) & SNELL_DISPATCH_SLOT_MASK; }
bool root_in_dispatch(uint segment, uint r) {
    uint slots = dispatch_slots();
    return slots <= 1u || (segment + r) % slots == dispatch_slot();
}

/// Loop sites of one root's work in integrate_segment: three trace call sites (each its loop and the body's sites),
/// four quadratures (two corrected integrals of two each) and the point value (P(found) is in closed form: no loop
/// since 88b2baf).
const uint k_loop_sites_integrate_root = 3u * (1u + k_loop_sites_trace_body) +
                                         4u * k_loop_sites_integrate_half_piece + k_loop_sites_piece_node_value;

/// integrate on the GPU (docs/volume_estimator.md), anchors [first, first + count) of K: twin of the CPU's
/// integrate_segment with one rule changed so that anchors need not meet in one invocation. Every root found at
/// anchor k is followed to the ends of its piece X, and X adds ∫ Tr·σ_s·c dt / P(some anchor lands on X) only
/// from the first anchor that lands on X (the lowest k: anchors are ordered in t); anchor k knows it is first when
/// X's lower end lies above anchor k − 1, so its downward trace stops at anchor k − 1. Each distinct piece is
/// thus credited once, as on the CPU (which skips roots on pieces it already followed): the same Horvitz–Thompson
/// estimator, unbiased. All anchors of a segment share one light point per light (its own RNG stream).
vec3 integrate_segment(uint medium, vec3 origin, vec3 d, float s_out, uint pixel, uint sample_index, uint segment) {
    GpuMedium m = media[medium];
    vec3 sigma_s = m.sigma_s_g.xyz;
    if (sigma_s.x <= 0.0 && sigma_s.y <= 0.0 && sigma_s.z <= 0.0) return vec3(0.0);
    vec3 sigma_t = sigma_s + m.sigma_a_eta.xyz;
    DistancePdf pdf = make_distance_pdf(s_out, (sigma_t.x + sigma_t.y + sigma_t.z) / 3.0);
    uint K = max(1u, frame.params.z);
    float eps = frame.options.z;
    TraceLine line;
    line.origin = origin, line.dir = d;
    line.t_lo = eps, line.t_hi = max(eps, s_out - eps);  // receivers ε_len inside (§10)
    line.l = vec3(0.0);
    line.l_at_infinity = false;
    line.eta = m.sigma_a_eta.w;
    line.eps_len = m.scale.y;
    line.index_matched = k_index_matched && (m.range.w & SNELL_MEDIUM_INDEX_MATCHED) != 0u;
    line.d_eff_min = frame.options.x;
    g_piece_medium = medium, g_piece_origin = origin, g_piece_dir = d;
    vec3 sum = vec3(0.0);
    uint first = dispatch.strata.x, last = min(K, dispatch.strata.x + dispatch.strata.y);
    for (uint k = first; k < last; ++k) {
        if (!loop_budget_left()) break;
        loop_count(1u);
        Rng unused;
        float s = stratum_distance(pdf, segment, k, K, pixel, sample_index, unused);
        float s_prev = k > 0u ? stratum_distance(pdf, segment, k - 1u, K, pixel, sample_index, unused) : -1e30;
        for (uint li = 0u; li < frame.size.z; ++li) {
            loop_count(1u + k_loop_sites_find_connections + 1u + k_loop_sites_integrate_root);
            Rng lrng = rng_make(pixel, sample_index, pcg4d(uvec4(segment, li, frame.params.x, 0x1197u)).x);
            LightPoint lp = sample_light(lights[li], m.bound, lrng);
            line.l = lp.y;
            line.l_at_infinity = lp.at_infinity;
            g_piece_light = lp;
            g_receivers++;
            uint n = find_connections(medium, line_at(line, s), lp.y, frame.options.x, lp.at_infinity);
            for (uint r = 0u; r < n; ++r) {
                if (!solver_loop_tick(k_loop_sites_integrate_root)) break;
                if (!root_in_dispatch(segment, r)) continue;
                Connection c = g_connections[r];
                vec3 value0 = piece_node_value(s, c);
                // A short shading piece is credited by its point value at every anchor on it (layouts.h,
                // SNELL_TRACE_SHORT_PIECE: a rule of this twin only, against f32 ghost roots), so one that reaches
                // the previous anchor is followed to its end to learn its length when the anchors are that close.
                bool shading_piece = !line.index_matched && !solver_triangle_from_gpu(solver_tris[c.triangle]).is_flat;
#if SNELL_F64
                // The f64 pipeline rejects ghost roots (triangle_solve.glsl, confirm_root), which is what the rule
                // guards against: every piece gets ∫/P(found), as on the CPU. sphere_1280, 48², 16 spp, seeds 1–4:
                // two-seed noise 2.94% with the rule, 2.55% without, 5% less CPU time (docs/benchmarks.md §5.1).
                float short_len = 0.0;
#else
                float short_len = SNELL_TRACE_SHORT_PIECE * (line.t_hi - line.t_lo);
#endif
                HalfPiece lo = trace_half_piece(line, s, c, value0, -1, s_prev);
                bool earlier = lo.passed_stop || lo.t_end <= s_prev;  // an earlier anchor's piece, if long
                if (earlier && (!shading_piece || s - s_prev >= short_len)) continue;
                if (earlier) lo = trace_half_piece(line, s, c, value0, -1, -1e30);
                vec3 piece = integrate_half_piece_corrected(lo.t_end, lo.end, sigma_t);
                HalfPiece hi = trace_half_piece(line, s, c, value0, 1, -1e30);
                piece += integrate_half_piece_corrected(hi.t_end, hi.end, sigma_t);
                if (shading_piece && hi.t_end - lo.t_end < short_len) {
                    sum += value0 / (distance_pdf(pdf, s) * float(K));
                    continue;
                }
                if (earlier) continue;
                // P(at least one anchor lands on [t_min, t_max]): anchor j is uniform on its stratum [j/K, (j+1)/K) of
                // the CDF, so P = 1 − Π_j (1 − q_j) with q_j the stratum's share covered. In closed form, without a
                // loop: a piece covering a whole stratum has P = 1, else it meets at most two strata. (The loop over
                // j that stood here was ended after its first pass by lavapipe on the bumpy sphere's sphere light —
                // g_loop 44 051, no budget hit counted, no truncation detected — so P was the first stratum's share
                // alone and the piece weighed 15× too much: seed 2, pixel (8, 33), sample 7, +21 to the red sum; the
                // CPU's twin, renderer/cpu/transport.cpp, keeps the loop, which computes the same product.)
                float u0 = distance_cdf(pdf, lo.t_end), u1 = distance_cdf(pdf, hi.t_end), miss = 1.0;
                float x0 = clamp(u0 * float(K), 0.0, float(K)), x1 = clamp(u1 * float(K), 0.0, float(K));
                float i0 = min(floor(x0), float(K) - 1.0), i1 = min(floor(x1), float(K) - 1.0);
                if (i1 - i0 >= 2.0) miss = 0.0;
                else if (i1 == i0) miss = 1.0 - clamp(x1 - x0, 0.0, 1.0);
                else miss = (1.0 - clamp(i1 - x0, 0.0, 1.0)) * (1.0 - clamp(x1 - i1, 0.0, 1.0));
                float p_found = 1.0 - miss;
                // A piece narrower than f32 resolves: its point estimate, which the piece integral tends to.
                if (p_found > 1e-6) sum += piece / p_found;
                else sum += value0 / (distance_pdf(pdf, s) * float(K));
            }
        }
    }
    return sum;
}

/// Strata [first, first + count) of K of the segment's single-scattering integral (transmittance-proportional
/// distance samples of the mean σ_t, uniform when optically thin), each with its own RNG stream keyed on the
/// segment and stratum so chunks of one eye sample split the work without changing it.
vec3 medium_segment(uint medium, vec3 origin, vec3 d, float s_out, uint pixel, uint sample_index, uint segment) {
    if (k_method == SNELL_METHOD_WALTER && k_volume_estimator == SNELL_VOLUME_INTEGRATE)
        return integrate_segment(medium, origin, d, s_out, pixel, sample_index, segment);
    GpuMedium m = media[medium];
    vec3 sigma_s = m.sigma_s_g.xyz;
    if (sigma_s.x <= 0.0 && sigma_s.y <= 0.0 && sigma_s.z <= 0.0) return vec3(0.0);
    vec3 sigma_t = sigma_s + m.sigma_a_eta.xyz;
    float sbar = (sigma_t.x + sigma_t.y + sigma_t.z) / 3.0;
    uint K = max(1u, frame.params.z);
    bool uniform_s = sbar * s_out < 1e-4;
    float norm = uniform_s ? 0.0 : 1.0 - exp(-sbar * s_out);
    float eps = frame.options.z;
    vec3 sum = vec3(0.0);
    uint first = dispatch.strata.x, last = min(K, dispatch.strata.x + dispatch.strata.y);
    for (uint k = first; k < last; ++k) {
        if (!loop_budget_left()) break;
        loop_count(1u);
        uint key = pcg4d(uvec4(segment, k, frame.params.x, 0x5e11u)).x;
        Rng rng = rng_make(pixel, sample_index, key);
        float xi = (float(k) + rng_next(rng)) / float(K);
        float s, pdf;
        if (uniform_s) {
            s = xi * s_out;
            pdf = 1.0 / s_out;
        } else {
            s = -log(1.0 - xi * norm) / sbar;
            pdf = sbar * exp(-sbar * s) / norm;
        }
        s = clamp(s, eps, max(eps, s_out - eps));
        Receiver r;
        r.position = origin + s * d;
        r.surface = false;
        r.towards_camera = -d;
        r.normal = vec3(0.0);
        r.albedo = vec3(0.0);
        r.g = m.sigma_s_g.w;
        vec3 l_ss = receive(medium, r, rng);
        sum += exp3(-sigma_t * s) * sigma_s * l_ss / (pdf * float(K));
    }
    return sum;
}

// --- opaque surfaces outside media ------------------------------------------------------------------------------

vec3 direct_outside(vec3 x, vec3 n, vec3 albedo, inout Rng rng) {
    vec3 sum = vec3(0.0);
    float eps = frame.options.z;
    for (uint li = 0u; li < frame.size.z; ++li) {
        loop_count(1u);
        GpuLight l = lights[li];
        float u0 = rng_next(rng), u1 = rng_next(rng);
        vec3 to_c = l.position_radius.xyz - x;
        float dist = length(to_c);
        float radius = l.position_radius.w;
        if (!k_sphere_lights || !(radius > 0.0)) {
            // Point and spot lights; a directional light's position_radius.xyz is ω_L, with no 1/dist².
            uint kind = uint(l.direction_kind.w);
            bool infinite = kind == SNELL_LIGHT_DIRECTIONAL;
            vec3 w = infinite ? l.position_radius.xyz : to_c / dist;
            float c = dot(n, w);
            float vis = c > 0.0 ? visibility_towards(x, l.position_radius.xyz, infinite, eps) : 0.0;
            if (vis == 0.0) continue;
            vec3 lit = vis * albedo / SNELL_PI * l.intensity.xyz * c;
            if (infinite) sum += lit;
            else if (kind == SNELL_LIGHT_SPOT)
                sum += lit * spot_falloff(l.direction_kind.xyz, l.spot_cone.xy, -w) / (dist * dist);
            else sum += lit / (dist * dist);
            continue;
        }
        if (dist <= radius) continue;
        float cos_max = sqrt(max(0.0, 1.0 - (radius / dist) * (radius / dist)));
        vec3 w = sample_uniform_cap(to_c / dist, cos_max, u0, u1);
        float c = dot(n, w);
        if (c <= 0.0) continue;
        float t = ray_sphere(x, w, l.position_radius.xyz, radius);
        float vis = t > 0.0 ? ray_visibility(x, w, eps, t) : 0.0;
        if (vis == 0.0) continue;
        sum += vis * albedo / SNELL_PI * sphere_radiance(l) * c * (2.0 * SNELL_PI * (1.0 - cos_max));
    }
    return sum;
}

// --- the eye chain ----------------------------------------------------------------------------------------------

uint g_leaks = 0u;

/// Where an eye path stands (the split's pending branches are kept as these).
struct PathState {
    vec3 pos;
    vec3 dir;
    vec3 throughput;
    uint inside;
    uint depth;
    float t_near;
};

/// Pending branches at most (k_split_depth ≤ SNELL_MAX_SPLIT_DEPTH: one per split event on the way down).
#define SNELL_PENDING_BRANCHES 3

/// The eye sample's first dispatch: its first chunk of strata in root slot 0 (surface terms are added here once).
bool first_chunk_of_sample() { return dispatch.strata.x == 0u && dispatch_slot() == 0u; }

/// One eye sample of transport.md, twin of trace_chain in renderer/cpu/transport.cpp: while depth < k_split_depth a
/// boundary or pane event follows both branches (reflection weighted by F, transmission by 1 − F, a pane's
/// pass-through by t·(1 − F); the reflected one waits on a small stack), deeper events choose one.
vec3 trace_eye_sample(uint pixel, uint sample_index) {
    uint width = frame.size.x, height = frame.size.y;
    uint px = pixel % width, py = pixel / width;
    Rng rng = rng_make(pixel, sample_index, frame.params.x);
    float fx = (float(px) + rng_next(rng)) / float(width), fy = (float(py) + rng_next(rng)) / float(height);
    float t_half = frame.camera_forward.w, aspect = frame.camera_right.w;
    PathState st;
    st.dir = normalize(frame.camera_forward.xyz + (2.0 * fx - 1.0) * t_half * aspect * frame.camera_right.xyz +
                       (1.0 - 2.0 * fy) * t_half * frame.camera_up.xyz);
    st.pos = frame.camera_position.xyz;
    st.throughput = vec3(1.0);
    st.inside = SNELL_NO_MEDIUM;
    st.depth = 0u;
    st.t_near = frame.camera_position.w;
    vec3 radiance = vec3(0.0);
    float eps = frame.options.z;
    bool first_chunk = first_chunk_of_sample();
    uint max_depth = frame.params.y;
    uint segment = 0u;
    PathState pending[SNELL_PENDING_BRANCHES];
    uint n_pending = 0u;
    for (;;) {
        if (!loop_budget_left()) break;
        loop_count(1u);
        for (; st.depth <= max_depth; ++st.depth) {
            if (!loop_budget_left()) break;
            loop_count(1u);
            Hit h = bvh_trace(st.pos, st.dir, st.t_near, 1e30, false);
            st.t_near = eps;
            if (st.inside != SNELL_NO_MEDIUM) {
                if (!h.hit) {
                    g_leaks++;
                    break;
                }
                radiance += st.throughput * medium_segment(st.inside, st.pos, st.dir, h.t, pixel, sample_index, segment++);
                GpuMedium m = media[st.inside];
                st.throughput *= exp3(-(m.sigma_s_g.xyz + m.sigma_a_eta.xyz) * h.t);
            }
            if (!h.hit) break;
            vec3 x = st.pos + h.t * st.dir;
            vec3 ng = geometric_normal(h.tri);
            GpuTriangle tr = scene_tris[h.tri];
            if (k_thin_panes && tr.info.z == SNELL_SURFACE_PANE) {
                // A thin pane (twin of pane_event in renderer/cpu/transport.cpp): its diffuse base (1 − t)(1 − F)
                // lit directly (in the first chunk, from its own RNG stream so that every chunk follows the same
                // path), then the mirror (F) and the straight pass-through (t·(1 − F)): both while depth <
                // k_split_depth, else one with probability F / (F + t(1 − F)), weighted by F + t(1 − F).
                GpuMaterial pm = materials[tr.info.x];
                bool front = dot(st.dir, ng) < 0.0;
                vec3 ns = interpolated_normal(h.tri, h.u, h.v, ng);
                vec3 n_face = front ? ns : -ns;
                float cos_i = -dot(st.dir, n_face);
                if (!(cos_i > 0.0)) break;
                vec3 split = pane_split(cos_i, pm.pane.y, pm.pane.x);
                if (k_opaque_outside && first_chunk && split.z > 0.0 && st.inside == SNELL_NO_MEDIUM) {
                    Rng drng = rng_make(pixel, sample_index, pcg4d(uvec4(st.depth, h.tri, frame.params.x, 0xd1f5u)).x);
                    radiance += st.throughput * split.z *
                                direct_outside(x + eps * (front ? ng : -ng), n_face, pm.albedo_kind.xyz, drng);
                }
                if (st.depth == max_depth) break;
                vec3 reflected = reflect_direction(st.dir, n_face);
                float side_r = dot(reflected, ng);
                bool reflect_ok = front ? side_r > 0.0 : side_r < 0.0;
                float go_on = split.x + split.y;
                if (!(go_on > 0.0)) break;
                bool both = st.depth < k_split_depth && split.x > 0.0 && split.y > 0.0 &&
                            n_pending < uint(SNELL_PENDING_BRANCHES);
                bool do_reflect = false;
                if (both) {
                    if (reflect_ok) {
                        PathState r = st;
                        r.throughput *= split.x;
                        r.dir = reflected;
                        r.pos = x + (side_r > 0.0 ? eps : -eps) * ng;
                        r.t_near = 0.0;
                        r.depth = st.depth + 1u;
                        pending[n_pending++] = r;
                    }
                    st.throughput *= split.y;
                } else {
                    do_reflect = rng_next(rng) * go_on < split.x;
                    if (do_reflect && !reflect_ok) break;
                    st.throughput *= go_on;
                }
                float side = do_reflect ? side_r : dot(st.dir, ng);
                st.dir = do_reflect ? reflected : st.dir;
                st.pos = x + (side > 0.0 ? eps : -eps) * ng;
                st.t_near = 0.0;
                continue;
            }
            if (tr.info.z != SNELL_SURFACE_BOUNDARY) {
                // Opaque Lambertian: counted once per eye sample (in the first chunk of strata).
                if (!first_chunk) break;
                vec3 n_face = dot(st.dir, ng) < 0.0 ? ng : -ng;
                vec3 n = interpolated_normal(h.tri, h.u, h.v, n_face);
                if (dot(n, n_face) < 0.0) n = -n;
                vec3 albedo = materials[tr.info.x].albedo_kind.xyz;
                vec3 at = x + eps * n_face;
                if (st.inside != SNELL_NO_MEDIUM) {
                    if (k_opaque_inside) {
                        Receiver r;
                        r.position = at;
                        r.surface = true;
                        r.towards_camera = vec3(0.0);
                        r.normal = n;
                        r.albedo = albedo;
                        r.g = 0.0;
                        radiance += st.throughput * receive(st.inside, r, rng);
                    }
                } else if (k_opaque_outside) {
                    radiance += st.throughput * direct_outside(at, n, albedo, rng);
                }
                break;
            }
            if (st.depth == max_depth) break;
            uint medium = tr.info.y;
            bool entering = dot(st.dir, ng) < 0.0;
            if ((entering && st.inside != SNELL_NO_MEDIUM) || (!entering && st.inside != medium)) {
                g_leaks++;
                break;
            }
            float eta = media[medium].sigma_a_eta.w;
            float n_i = entering ? 1.0 : eta, n_t = entering ? eta : 1.0;
            vec3 ns = interpolated_normal(h.tri, h.u, h.v, ng);
            vec3 n_face = entering ? ns : -ns;
            float cos_i = -dot(st.dir, n_face);
            if (!(cos_i > 0.0)) break;
            float cos_t = 0.0;
            float F = fresnel_dielectric(cos_i, n_i, n_t, cos_t);
            vec3 reflected = reflect_direction(st.dir, n_face);
            vec3 refracted = refract_direction(st.dir, n_face, n_i, n_t, cos_t);
            // With shading normals a branch must still leave on the geometrically right side.
            float side_r = dot(reflected, ng), side_t = dot(refracted, ng);
            bool reflect_ok = entering ? side_r > 0.0 : side_r < 0.0;
            bool refract_ok = F < 1.0 && (entering ? side_t < 0.0 : side_t > 0.0);
            bool split = st.depth < k_split_depth && F > 0.0 && F < 1.0 && n_pending < uint(SNELL_PENDING_BRANCHES);
            bool do_reflect;
            if (split) {
                if (reflect_ok) {
                    PathState r = st;
                    r.throughput *= F;
                    r.dir = reflected;
                    r.pos = x + (side_r > 0.0 ? eps : -eps) * ng;
                    r.t_near = 0.0;
                    r.depth = st.depth + 1u;
                    pending[n_pending++] = r;
                }
                if (!refract_ok) break;
                st.throughput *= 1.0 - F;
                do_reflect = false;
            } else {
                do_reflect = rng_next(rng) < F;
                if (do_reflect ? !reflect_ok : !refract_ok) break;
            }
            if (!do_reflect) {
                st.throughput *= (n_i / n_t) * (n_i / n_t);
                st.inside = entering ? medium : SNELL_NO_MEDIUM;
            }
            float side = do_reflect ? side_r : side_t;
            st.dir = do_reflect ? reflected : refracted;
            st.pos = x + (side > 0.0 ? eps : -eps) * ng;
            st.t_near = 0.0;
        }
        if (n_pending == 0u) break;
        st = pending[--n_pending];
    }
    return radiance;
}

#endif
