// Culling tests (method.md §6). Derivations are in the spec; comments here say why each bound holds.
#include "solver/cull.h"

#include "core/math.h"
#include "shared/layouts.h"
#include "solver/solver_types.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snell::solver {

namespace {

/// An angle in [0, π] held as its cosine and (non-negative) sine, so that sums of angles and comparisons need
/// no trigonometry; `full` marks a sum that reached past π (then no comparison against it can cull).
struct Angle {
    double c = 1, s = 0;
    bool full = false;
};

Angle angle_cs(double c, double s) { return {c, std::max(0.0, s), false}; }

/// θa + θb by the addition formulas; past π the sum is "full".
Angle operator+(const Angle& a, const Angle& b) {
    if (a.full || b.full || b.c < -a.c) return {-1, 0, true};  // θb > π − θa ⟺ cos θb < −cos θa
    return angle_cs(a.c * b.c - a.s * b.s, a.s * b.c + a.c * b.s);
}

/// angle(x, y) > limit + ε_ang for unit x, y, conservatively: cos is 1-Lipschitz, so cos(limit + ε) ≥
/// cos(limit) − ε, and "dot < cos(limit) − ε" implies the angle exceeds limit + ε.
bool angle_exceeds(const glm::dvec3& x, const glm::dvec3& y, const Angle& limit) {
    return !limit.full && glm::dot(x, y) < limit.c - tol::angle;
}

Angle cone_angle(const NormalCone& c) { return angle_cs(c.cos_angle, c.sin_angle); }

const Angle k_right_angle{0.0, 1.0, false};

}  // namespace

namespace {

/// The limits of §1.4 that depend on η alone: five trigonometric calls, kept per thread for the last η seen (every
/// query of a boundary has the same η), so a query pays them once per boundary change instead of every time.
struct EtaLimits {
    double eta = -1, theta_v_max = 0, theta_l_max = 0, delta_max = 0, sin_delta = 0, tan_half_delta = 0;
};

const EtaLimits& eta_limits(double eta) {
    thread_local EtaLimits c;
    if (!(c.eta == eta)) {
        c.eta = eta;
        c.theta_v_max = std::asin(std::min(1.0, 1.0 / eta));
        c.theta_l_max = std::asin(std::min(1.0, eta));
        c.delta_max = std::acos(std::min(eta, 1.0 / eta));
        c.sin_delta = std::sin(c.delta_max);
        c.tan_half_delta = std::tan(0.5 * c.delta_max);
    }
    return c;
}

}  // namespace

CullFrame make_cull_frame(const glm::dvec3& v, const glm::dvec3& l, double eta, bool l_at_infinity) {
    const EtaLimits& e = eta_limits(eta);
    CullFrame f;
    f.v = v, f.l = l, f.eta = eta;
    f.l_at_infinity = l_at_infinity;
    f.sigma = eta > 1 ? 1.0 : -1.0;
    f.kappa = std::min(eta, 1.0 / eta);
    f.theta_v_max = e.theta_v_max;
    f.theta_l_max = e.theta_l_max;
    f.delta_max = e.delta_max;
    f.ell = glm::length(l - v);
    f.axis = f.ell > 0 ? (l - v) / f.ell : glm::dvec3(0, 0, 1);
    f.mid = 0.5 * (v + l);
    double sd = e.sin_delta;
    f.spindle_r = sd > 0 ? f.ell / (2 * sd) : 1e300;
    f.spindle_c = f.spindle_r * f.kappa;
    f.rho_max = 0.5 * f.ell * e.tan_half_delta;
    if (l_at_infinity) {  // no segment V–L: the spindle tests use the cone from V (cull_spindle_node/exact)
        f.ell = std::numeric_limits<double>::infinity();
        f.axis = l, f.mid = v;
        f.spindle_r = f.spindle_c = f.rho_max = std::numeric_limits<double>::infinity();
    }
    return f;
}

void set_spot_cone(CullFrame& f, const SpotCone& s, double eps_len) {
    f.spot = true;
    f.spot_axis = s.axis;
    // The slack is an angle added to θ_outer (not only ε_ang on its cosine): a root culled here is then more than the
    // slack beyond the cone, where the falloff's argument cos θ·scale + offset is below 0 by far more than either
    // twin's rounding of it (shared/layouts.h).
    const double limit = s.outer + double(gpu_layout::SNELL_SPOT_CULL_SLACK);
    f.spot_cos = std::cos(limit), f.spot_sin = std::sin(limit);
    if (limit >= k_pi) f.spot_cos = -1, f.spot_sin = 0;  // a cone past π: nothing lies outside it
    f.band_abs = eps_len;
    f.band_rel = 10.0 * tol::gauss_newton;  // band_width() of triangle_solve.cpp
}

SphereView view_sphere(const CullFrame& f, const glm::dvec3& center, double radius) {
    SphereView s;
    if (f.l_at_infinity) {
        // Every P sees a light at infinity in the one direction ω_L: θ_L = 0 whatever the sphere.
        glm::dvec3 dv = f.v - center;
        double lv = glm::length(dv);
        if (lv <= radius) {
            s.contains = true;
            return s;
        }
        s.v_hat = dv / lv, s.l_hat = f.l;
        s.sin_v = radius / lv, s.cos_v = std::sqrt(std::max(0.0, 1 - s.sin_v * s.sin_v));
        return s;
    }
    glm::dvec3 dv = f.v - center, dl = f.l - center;
    double lv = glm::length(dv), ll = glm::length(dl);
    if (lv <= radius || ll <= radius) {
        s.contains = true;
        return s;
    }
    // Every P in the sphere sees V within θ_V of v̂ and L within θ_L of l̂.
    s.v_hat = dv / lv, s.l_hat = dl / ll;
    s.sin_v = radius / lv, s.cos_v = std::sqrt(std::max(0.0, 1 - s.sin_v * s.sin_v));
    s.sin_l = radius / ll, s.cos_l = std::sqrt(std::max(0.0, 1 - s.sin_l * s.sin_l));
    return s;
}

bool cull_cone_sidedness(const SphereView& s, const NormalCone& cone) {
    if (s.contains || cone.angle >= k_pi) return false;
    // L outside needs angle(w_l, n) < π/2, so angle(l̂, a) < π/2 + φ + θ_L; V inside likewise with −a.
    Angle base = k_right_angle + cone_angle(cone);
    return angle_exceeds(s.l_hat, cone.axis, base + angle_cs(s.cos_l, s.sin_l)) ||
           angle_exceeds(s.v_hat, -cone.axis, base + angle_cs(s.cos_v, s.sin_v));
}

bool cull_critical_angle(const CullFrame& f, const SphereView& s, const NormalCone& cone) {
    if (s.contains || cone.angle >= k_pi) return false;
    // At a root θ_V <= θ_V,max and θ_L <= θ_L,max (§1.4), measured against the shading normal in the cone.
    const double sv = std::min(1.0, 1.0 / f.eta), sl = std::min(1.0, f.eta);
    Angle v_max = angle_cs(std::sqrt(1 - sv * sv), sv), l_max = angle_cs(std::sqrt(1 - sl * sl), sl);
    Angle phi = cone_angle(cone);
    return angle_exceeds(s.v_hat, -cone.axis, v_max + phi + angle_cs(s.cos_v, s.sin_v)) ||
           angle_exceeds(s.l_hat, cone.axis, l_max + phi + angle_cs(s.cos_l, s.sin_l));
}

double point_segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    glm::dvec3 ab = b - a;
    double len2 = glm::dot(ab, ab);
    double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

bool cull_spindle_node(const CullFrame& f, const SphereView& s, const glm::dvec3& center, double radius) {
    // A light at infinity has no segment VL, and no capsule: the cone test below is the whole spindle (with θ_L = 0
    // it says angle(P − V, ω_L) ≤ δ_max for some P in the sphere, the spindle's limit as L recedes along ω_L).
    if (f.l_at_infinity) {
        if (s.contains) return false;
        Angle delta = angle_cs(f.kappa, std::sqrt(std::max(0.0, 1 - f.kappa * f.kappa)));
        return angle_exceeds(s.v_hat, -s.l_hat, delta + angle_cs(s.cos_v, s.sin_v));
    }
    // Every root lies within ρ_max of the segment VL (the spindle is inside that capsule).
    double slack = tol::angle * std::max(f.ell, 1e-300);
    if (point_segment_distance(center, f.v, f.l) - radius > f.rho_max + slack) return true;
    if (s.contains) return false;
    // The deviation angle(w_v, −w_l) <= δ_max, and w_v, w_l stay within θ_V, θ_L of v̂, l̂.
    Angle delta = angle_cs(f.kappa, std::sqrt(std::max(0.0, 1 - f.kappa * f.kappa)));
    return angle_exceeds(s.v_hat, -s.l_hat, delta + angle_cs(s.cos_v, s.sin_v) + angle_cs(s.cos_l, s.sin_l));
}

bool cull_spindle_exact(const CullFrame& f, const glm::dvec3& center, double radius) {
    if (f.l_at_infinity) {
        // The lemon's limit is the cone {P : angle(P − V, ω_L) ≤ δ_max}; the sphere misses it when its centre's
        // direction from V is farther from ω_L than δ_max plus the sphere's angular radius seen from V.
        glm::dvec3 dv = f.v - center;
        double lv = glm::length(dv);
        if (lv <= radius) return false;
        double sin_r = radius / lv;
        Angle delta = angle_cs(f.kappa, std::sqrt(std::max(0.0, 1 - f.kappa * f.kappa)));
        return angle_exceeds(dv / lv, -f.l, delta + angle_cs(std::sqrt(std::max(0.0, 1 - sin_r * sin_r)), sin_r));
    }
    // Distance from the sphere centre to the convex lemon z² + (ρ + c)² <= R² (method.md §6.4).
    glm::dvec3 q = center - f.mid;
    double z = glm::dot(q, f.axis);
    double rho = glm::length(q - z * f.axis);
    double R = f.spindle_r, c = f.spindle_c;
    double qd = std::hypot(z, rho + c);
    double dist;
    if (qd <= R) dist = 0.0;
    else if (R * (rho + c) / qd >= c) dist = qd - R;  // the radial projection lands on the arc
    else dist = std::min(glm::length(center - f.v), glm::length(center - f.l));  // nearest point is a tip
    return dist > radius + tol::angle * std::max(f.ell, 1e-300);
}

bool cull_half_vector_cone(const CullFrame& f, const SphereView& s, const NormalCone& cone) {
    if (s.contains || cone.angle >= k_pi) return false;
    // h̃ = η w_v + w_l lies in the ball (c_H, r_H): a unit vector within θ of an axis is within 2 sin(θ/2) of it.
    glm::dvec3 c_h = f.eta * s.v_hat + s.l_hat;
    // sin(θ/2) = sqrt((1 − cos θ)/2)
    double r_h = 2 * f.eta * std::sqrt(0.5 * (1 - s.cos_v)) + 2 * std::sqrt(0.5 * (1 - s.cos_l));
    double len = glm::length(c_h);
    if (len <= r_h) return false;
    double sin_h = r_h / len;
    // At a root h̃ ∥ −σN_s, and N_s lies within φ of a.
    return angle_exceeds(c_h / len, -f.sigma * cone.axis,
                         angle_cs(std::sqrt(std::max(0.0, 1 - sin_h * sin_h)), sin_h) + cone_angle(cone));
}

bool cull_plane_sidedness(const CullFrame& f, const SolverTriangle& t) {
    const glm::dvec3 to_l = f.l_at_infinity ? f.l : f.l - t.p0;  // L above the plane, or ω_L pointing out of it
    return !(glm::dot(to_l, t.ng) > 0 && glm::dot(f.v - t.p0, t.ng) < 0);
}

bool cull_spot_cone(const CullFrame& f, const glm::dvec3& center, double radius) {
    if (!f.spot || f.spot_cos <= -1) return false;
    // A root of a triangle in the sphere lies within its ownership band β of the triangle, and a root it merged with
    // (de-duplication, 2β) within 3β of that: 4β, with β taken at the sphere's far side, holds both (β grows with
    // |V − P| by band_rel ≤ 1e-4, so the band's own growth over 4β is far inside the fourth β).
    const double beta = std::max(f.band_abs, f.band_rel * (glm::length(f.v - center) + radius));
    const double r = radius + 4 * beta;
    const glm::dvec3 d = center - f.l;
    const double dist = glm::length(d);
    if (dist <= r) return false;  // L inside the widened sphere: directions towards it cover the whole sphere
    // Every P in the sphere is seen from L within θ_s = asin(r/|C − L|) of the centre's direction.
    const double sin_s = r / dist;
    const Angle sphere = angle_cs(std::sqrt(std::max(0.0, 1 - sin_s * sin_s)), sin_s);
    return angle_exceeds(d / dist, f.spot_axis, angle_cs(f.spot_cos, f.spot_sin) + sphere);
}

}  // namespace snell::solver
