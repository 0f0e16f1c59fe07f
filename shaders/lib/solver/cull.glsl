// Conservative culling tests for tree nodes and triangles (method.md §6), GLSL twin of renderer/solver/cull.cpp:
// sidedness, critical-angle cone, spindle and half-vector cone, and a spot light's outer cone. Each returns true when
// NO valid path V–P–L can have P inside the bounded set (the spot cone's: none that carries light); every threshold carries the slack ε_ang (tol_angle), so f32 rounding never
// culls a real root. Angles are held as cosine and sine (no trigonometry per test), as on the CPU.
#ifndef SNELL_SOLVER_CULL_GLSL
#define SNELL_SOLVER_CULL_GLSL

#include "lib/sampling.glsl"
#include "lib/solver/solver_types.glsl"
#include "lib/solver/boundary_mesh.glsl"

/// Per-query constants shared by every test: V, L, η and the derived limits of method.md §1.4.
struct CullFrame {
    vec3 v;
    vec3 l;             ///< the light point L, or the unit ω_L towards a light at infinity
    bool l_at_infinity; ///< directional light: θ_L = 0 from every set, the spindle is a cone from V
    float eta;
    float sigma;        ///< sgn(η − 1)
    float kappa;        ///< min(η, 1/η) = cos δ_max
    float theta_v_max;  ///< asin(min(1, 1/η))
    float theta_l_max;  ///< asin(min(1, η))
    float delta_max;    ///< acos κ
    float sin_delta;    ///< sin δ_max = sqrt(1 − κ²), = cos θ_V,max (η > 1) or cos θ_L,max (η < 1); f32 twin only
    float rho_max;      ///< spindle's largest radius (ℓ/2)·tan(δ_max/2)
    float spindle_r;    ///< R = ℓ/(2 sin δ_max)
    float spindle_c;    ///< c = R κ
    float ell;          ///< |L − V| (0 for a light at infinity: the spindle tests use the cone from V instead)
    vec3 axis;          ///< (L − V)/ℓ
    vec3 mid;           ///< (V + L)/2
    // A spot light's outer cone (set_spot_cone; `spot` false for every other light).
    bool spot;
    vec3 spot_axis;     ///< unit direction of travel of the spot's light
    float spot_cos, spot_sin;  ///< cos and sin of θ_outer + SNELL_SPOT_CULL_SLACK (f64 on the host, GpuLight::spot_cone.zw)
    float band_abs, band_rel;  ///< a root's ownership band β = max(band_abs, band_rel·|V − P|) (triangle_solve.glsl)
};

/// A spot light's outer cone as the culls see it (C++ solver::SpotCone, here with its limit's cosine and sine).
struct SpotCone {
    bool on;            ///< false: no spot-cone cull (another kind of light, or SolverOptions::cull_spot off)
    vec3 axis;          ///< unit direction of travel
    float cos_limit, sin_limit;  ///< θ_outer + SNELL_SPOT_CULL_SLACK
};
const SpotCone k_no_spot = SpotCone(false, vec3(0.0, 0.0, -1.0), -1.0, 0.0);

/// Angles of a bounding sphere seen from V and L (method.md §6.1).
struct SphereView {
    bool contains;      ///< V or L inside the sphere: no cone test may cull
    vec3 v_hat, l_hat;
    float sin_v, cos_v; ///< θ_V = asin(r/|V − C|) as its sine and cosine
    float sin_l, cos_l; ///< θ_L likewise
};

/// An angle in [0, π] as its cosine and non-negative sine; `full` marks a sum past π (nothing compares against it).
struct Angle {
    float c, s;
    bool full;
};

Angle angle_cs(float c, float s) { return Angle(c, max(0.0, s), false); }

/// θa + θb by the addition formulas (the CPU's operator+); past π the sum is "full".
Angle angle_add(Angle a, Angle b) {
    if (a.full || b.full || b.c < -a.c) return Angle(-1.0, 0.0, true);  // θb > π − θa ⟺ cos θb < −cos θa
    return angle_cs(a.c * b.c - a.s * b.s, a.s * b.c + a.c * b.s);
}

/// angle(x, y) > limit + ε_ang for unit x, y: cos is 1-Lipschitz, so dot < cos(limit) − ε implies it.
bool angle_exceeds(vec3 x, vec3 y, Angle limit) { return !limit.full && dot(x, y) < limit.c - tol_angle; }

Angle cone_angle(NormalCone c) { return angle_cs(c.cos_angle, c.sin_angle); }

const Angle k_right_angle = Angle(0.0, 1.0, false);

/// sin(θ/2) from sin θ and cos θ, θ ∈ [0, π/2]. The CPU's sqrt((1 − cos θ)/2) cancels in f32 (θ = 1e-4 gives
/// cos θ = 1 exactly and sin(θ/2) = 0, which would shrink the H-cone and cull real roots); s/sqrt(2(1 + c)) is
/// the same quantity without the cancellation.
float half_angle_sin(float s, float c) { return s / sqrt(2.0 * (1.0 + c)); }

CullFrame make_cull_frame(vec3 v, vec3 l, float eta, bool l_at_infinity) {
    CullFrame f;
    f.v = v, f.l = l, f.eta = eta;
    f.l_at_infinity = l_at_infinity;
    f.sigma = eta > 1.0 ? 1.0 : -1.0;
    f.kappa = min(eta, 1.0 / eta);
    f.theta_v_max = asin(min(1.0, 1.0 / eta));
    f.theta_l_max = asin(min(1.0, eta));
    f.delta_max = acos(f.kappa);
    f.ell = length(l - v);
    f.axis = f.ell > 0.0 ? (l - v) / f.ell : vec3(0.0, 0.0, 1.0);
    f.mid = 0.5 * (v + l);
    // sin δ_max = sqrt((1 − κ)(1 + κ)) with 1 − κ = (η − 1)/η or 1 − η, exact differences: sqrt(1 − κ²) in f32
    // loses half its digits near η = 1 (6e-4 relative at η = 1.0001, which moved the spindle's tips by 5e-5·ℓ).
    float one_minus_kappa = eta > 1.0 ? (eta - 1.0) / eta : 1.0 - eta;
    float sd = sqrt(max(0.0, one_minus_kappa * (1.0 + f.kappa)));
    f.sin_delta = sd;
    f.spindle_r = sd > 0.0 ? f.ell / (2.0 * sd) : 3.0e38;
    f.spindle_c = f.spindle_r * f.kappa;
    f.rho_max = 0.5 * f.ell * sd / (1.0 + f.kappa);  // (ℓ/2)·tan(δ_max/2), trig-free
    if (l_at_infinity) {  // no segment V–L (the C++ twin stores ∞ here; f32 keeps finite values, unused)
        f.ell = 0.0, f.axis = l, f.mid = v;
        f.spindle_r = f.spindle_c = f.rho_max = 3.0e38;
    }
    f.spot = false, f.spot_axis = vec3(0.0, 0.0, -1.0), f.spot_cos = -1.0, f.spot_sin = 0.0;
    f.band_abs = 0.0, f.band_rel = 0.0;
    return f;
}

/// Arms the spot-cone cull of frame f (whose L is the spot's position); eps_len is the query's ε_len (the band's floor).
void set_spot_cone(inout CullFrame f, SpotCone s, float eps_len) {
    f.spot = s.on && !f.l_at_infinity;
    f.spot_axis = s.axis, f.spot_cos = s.cos_limit, f.spot_sin = s.sin_limit;
    f.band_abs = eps_len;
    f.band_rel = 10.0 * tol_gauss_newton;  // band_width() of triangle_solve.glsl
}

CullFrame make_cull_frame(vec3 v, vec3 l, float eta) { return make_cull_frame(v, l, eta, false); }

SphereView view_sphere(CullFrame f, vec3 center, float radius) {
    SphereView s;
    s.contains = false;
    s.v_hat = vec3(0.0), s.l_hat = vec3(0.0);
    s.sin_v = 0.0, s.cos_v = 1.0, s.sin_l = 0.0, s.cos_l = 1.0;
    // Every P sees a light at infinity in the one direction ω_L: θ_L = 0 whatever the sphere.
    vec3 dv = f.v - center, dl = f.l_at_infinity ? f.l : f.l - center;
    float lv = length(dv), ll = f.l_at_infinity ? 3.0e38 : length(dl);
    if (lv <= radius || ll <= radius) {
        s.contains = true;
        return s;
    }
    // Every P in the sphere sees V within θ_V of v̂ and L within θ_L of l̂. In f32 the sine is rounded UP by 4 ulps
    // (it carries ~2 ulps from the length and the division) and the cosine taken as sqrt((1 − s)(1 + s)), whose
    // factors are exact or relative-exact: θ_V is then never under-estimated, where sqrt(1 − s²) erred by up to
    // 6e-4 in cos θ_V with V just outside the sphere (sqrt of a cancelled difference).
    s.v_hat = dv / lv, s.l_hat = f.l_at_infinity ? f.l : dl / ll;  // ω_L is already unit (dl/3e38 would vanish)
    s.sin_v = min(1.0, radius / lv * (1.0 + 4.0 * k_float_epsilon));
    s.cos_v = sqrt((1.0 - s.sin_v) * (1.0 + s.sin_v));
    if (f.l_at_infinity) return s;  // l̂ = ω_L, θ_L = 0
    s.sin_l = min(1.0, radius / ll * (1.0 + 4.0 * k_float_epsilon));
    s.cos_l = sqrt((1.0 - s.sin_l) * (1.0 + s.sin_l));
    return s;
}

/// §6.2 cone sidedness: no normal of the cone can have L outside and V inside.
bool cull_cone_sidedness(SphereView s, NormalCone cone) {
    if (s.contains || cone.angle >= SNELL_PI) return false;
    // L outside needs angle(w_l, n) < π/2, so angle(l̂, a) < π/2 + φ + θ_L; V inside likewise with −a.
    Angle base = angle_add(k_right_angle, cone_angle(cone));
    return angle_exceeds(s.l_hat, cone.axis, angle_add(base, angle_cs(s.cos_l, s.sin_l))) ||
           angle_exceeds(s.v_hat, -cone.axis, angle_add(base, angle_cs(s.cos_v, s.sin_v)));
}

/// §6.3 critical-angle cone: at a root θ_V <= θ_V,max and θ_L <= θ_L,max against the shading normal.
bool cull_critical_angle(CullFrame f, SphereView s, NormalCone cone) {
    if (s.contains || cone.angle >= SNELL_PI) return false;
    // cos θ_V,max = sin δ_max for η > 1 (θ_L,max = 90°), and cos θ_L,max = sin δ_max for η < 1 (θ_V,max = 90°).
    bool dense = f.eta > 1.0;
    Angle v_max = dense ? angle_cs(f.sin_delta, 1.0 / f.eta) : k_right_angle;
    Angle l_max = dense ? k_right_angle : angle_cs(f.sin_delta, f.eta);
    Angle phi = cone_angle(cone);
    return angle_exceeds(s.v_hat, -cone.axis, angle_add(angle_add(v_max, phi), angle_cs(s.cos_v, s.sin_v))) ||
           angle_exceeds(s.l_hat, cone.axis, angle_add(angle_add(l_max, phi), angle_cs(s.cos_l, s.sin_l)));
}

/// Distance from p to the segment [a, b].
float point_segment_distance(vec3 p, vec3 a, vec3 b) {
    vec3 ab = b - a;
    float len2 = dot(ab, ab);
    float t = len2 > 0.0 ? clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return length(p - (a + t * ab));
}

/// §6.4 spindle for nodes: capsule distance and the bounding-sphere cone test.
bool cull_spindle_node(CullFrame f, SphereView s, vec3 center, float radius) {
    // Every root lies within ρ_max of the segment VL (the spindle is inside that capsule). A light at infinity has no
    // segment and no capsule: the cone test below (θ_L = 0) is its whole spindle, as in the C++ twin.
    float slack = tol_angle * max(f.ell, 1e-30);
    if (!f.l_at_infinity && point_segment_distance(center, f.v, f.l) - radius > f.rho_max + slack) return true;
    if (s.contains) return false;
    // The deviation angle(w_v, −w_l) <= δ_max, and w_v, w_l stay within θ_V, θ_L of v̂, l̂.
    Angle delta = angle_cs(f.kappa, f.sin_delta);
    return angle_exceeds(s.v_hat, -s.l_hat, angle_add(angle_add(delta, angle_cs(s.cos_v, s.sin_v)), angle_cs(s.cos_l, s.sin_l)));
}

/// §6.4 exact sphere-versus-spindle distance test (triangles): distance from the centre to the convex lemon
/// z² + (ρ + c)² <= R².
bool cull_spindle_exact(CullFrame f, vec3 center, float radius) {
    if (f.l_at_infinity) {
        // The lemon's limit, the cone {P : angle(P − V, ω_L) ≤ δ_max}, against the sphere seen from V (the C++ twin);
        // the sine rounded up as in view_sphere.
        vec3 dv = f.v - center;
        float lv = length(dv);
        if (lv <= radius) return false;
        float sin_r = min(1.0, radius / lv * (1.0 + 4.0 * k_float_epsilon));
        return angle_exceeds(dv / lv, -f.l, angle_add(angle_cs(f.kappa, f.sin_delta),
                                                      angle_cs(sqrt((1.0 - sin_r) * (1.0 + sin_r)), sin_r)));
    }
    vec3 q = center - f.mid;
    float z = dot(q, f.axis);
    float rho = length(q - z * f.axis);
    float R = f.spindle_r, c = f.spindle_c;
    float qd = length(vec2(z, rho + c));
    float dist;
    if (qd <= R) dist = 0.0;
    else if (R * (rho + c) / qd >= c) dist = qd - R;                     // the radial projection lands on the arc
    else dist = min(length(center - f.v), length(center - f.l));       // nearest point is a tip
    return dist > radius + tol_angle * max(f.ell, 1e-30);
}

/// §6.5 half-vector cone.
bool cull_half_vector_cone(CullFrame f, SphereView s, NormalCone cone) {
    if (s.contains || cone.angle >= SNELL_PI) return false;
    // h̃ = η w_v + w_l lies in the ball (c_H, r_H): a unit vector within θ of an axis is within 2 sin(θ/2) of it.
    vec3 c_h = f.eta * s.v_hat + s.l_hat;
    float r_h = 2.0 * f.eta * half_angle_sin(s.sin_v, s.cos_v) + 2.0 * half_angle_sin(s.sin_l, s.cos_l);
    float len = length(c_h);
    if (len <= r_h) return false;
    float sin_h = r_h / len;
    // At a root h̃ ∥ −σN_s, and N_s lies within φ of a.
    return angle_exceeds(c_h / len, -f.sigma * cone.axis,
                         angle_add(angle_cs(sqrt(max(0.0, 1.0 - sin_h * sin_h)), sin_h), cone_angle(cone)));
}

/// §6.2 exact plane sidedness of a triangle: L above and V below its plane.
bool cull_plane_sidedness(CullFrame f, SolverTriangle t) {
    vec3 to_l = f.l_at_infinity ? f.l : f.l - t.p0;  // L above the plane, or ω_L pointing out of it
    return !(dot(to_l, t.ng) > 0.0 && dot(f.v - t.p0, t.ng) < 0.0);
}

/// Spot cone (issue 14 item 2, the C++ cull_spot_cone): the sphere widened by 4β (a root's ownership band and the
/// de-duplication radius, β at the sphere's far side) lies beyond θ_outer + SNELL_SPOT_CULL_SLACK of the spot's axis
/// seen from L, so every root it holds has a spot falloff of exactly 0. The slack (shared/layouts.h) is an angle,
/// far above the f32 rounding of this test and of the falloff; the sine is rounded up as in view_sphere.
bool cull_spot_cone(CullFrame f, vec3 center, float radius) {
    if (!f.spot || f.spot_cos <= -1.0) return false;
    float beta = max(f.band_abs, f.band_rel * (length(f.v - center) + radius));
    float r = radius + 4.0 * beta;
    vec3 d = center - f.l;
    float dist = length(d);
    if (dist <= r) return false;
    float sin_s = min(1.0, r / dist * (1.0 + 4.0 * k_float_epsilon));
    Angle sphere = angle_cs(sqrt((1.0 - sin_s) * (1.0 + sin_s)), sin_s);
    return angle_exceeds(d / dist, f.spot_axis, angle_add(angle_cs(f.spot_cos, f.spot_sin), sphere));
}

#endif
