// Culling tests (method.md §6). Derivations are in the spec; comments here say why each bound holds.
#include "solver/cull.h"

#include "core/math.h"
#include "solver/solver_types.h"

#include <algorithm>
#include <cmath>

namespace snell::solver {

namespace {

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

} // namespace

CullFrame make_cull_frame(const glm::dvec3& v, const glm::dvec3& l, double eta) {
    CullFrame f;
    f.v = v, f.l = l, f.eta = eta;
    f.sigma = eta > 1 ? 1.0 : -1.0;
    f.kappa = std::min(eta, 1.0 / eta);
    f.theta_v_max = std::asin(std::min(1.0, 1.0 / eta));
    f.theta_l_max = std::asin(std::min(1.0, eta));
    f.delta_max = std::acos(f.kappa);
    f.ell = glm::length(l - v);
    f.axis = f.ell > 0 ? (l - v) / f.ell : glm::dvec3(0, 0, 1);
    f.mid = 0.5 * (v + l);
    double sd = std::sin(f.delta_max);
    f.spindle_r = sd > 0 ? f.ell / (2 * sd) : 1e300;
    f.spindle_c = f.spindle_r * f.kappa;
    f.rho_max = 0.5 * f.ell * std::tan(0.5 * f.delta_max);
    return f;
}

SphereView view_sphere(const CullFrame& f, const glm::dvec3& center, double radius) {
    SphereView s;
    glm::dvec3 dv = f.v - center, dl = f.l - center;
    double lv = glm::length(dv), ll = glm::length(dl);
    if (lv <= radius || ll <= radius) {
        s.contains = true;
        return s;
    }
    // Every P in the sphere sees V within θ_V of v̂ and L within θ_L of l̂.
    s.v_hat = dv / lv, s.l_hat = dl / ll;
    s.theta_v = std::asin(std::min(1.0, radius / lv));
    s.theta_l = std::asin(std::min(1.0, radius / ll));
    return s;
}

bool cull_cone_sidedness(const SphereView& s, const NormalCone& cone) {
    if (s.contains || cone.angle >= k_pi) return false;
    // L outside needs angle(w_l, n) < π/2, so angle(l̂, a) < π/2 + φ + θ_L; V inside likewise with −a.
    const double half = 0.5 * k_pi;
    return angle_between(s.l_hat, cone.axis) > half + cone.angle + s.theta_l + tol::angle ||
           angle_between(s.v_hat, -cone.axis) > half + cone.angle + s.theta_v + tol::angle;
}

bool cull_critical_angle(const CullFrame& f, const SphereView& s, const NormalCone& cone) {
    if (s.contains || cone.angle >= k_pi) return false;
    // At a root θ_V <= θ_V,max and θ_L <= θ_L,max (§1.4), measured against the shading normal in the cone.
    return angle_between(s.v_hat, -cone.axis) > f.theta_v_max + cone.angle + s.theta_v + tol::angle ||
           angle_between(s.l_hat, cone.axis) > f.theta_l_max + cone.angle + s.theta_l + tol::angle;
}

double point_segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    glm::dvec3 ab = b - a;
    double len2 = glm::dot(ab, ab);
    double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

bool cull_spindle_node(const CullFrame& f, const SphereView& s, const glm::dvec3& center, double radius) {
    // Every root lies within ρ_max of the segment VL (the spindle is inside that capsule).
    double slack = tol::angle * std::max(f.ell, 1e-300);
    if (point_segment_distance(center, f.v, f.l) - radius > f.rho_max + slack) return true;
    if (s.contains) return false;
    // The deviation angle(w_v, −w_l) <= δ_max, and w_v, w_l stay within θ_V, θ_L of v̂, l̂.
    return angle_between(s.v_hat, -s.l_hat) > f.delta_max + s.theta_v + s.theta_l + tol::angle;
}

bool cull_spindle_exact(const CullFrame& f, const glm::dvec3& center, double radius) {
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
    double r_h = 2 * f.eta * std::sin(0.5 * s.theta_v) + 2 * std::sin(0.5 * s.theta_l);
    double len = glm::length(c_h);
    if (len <= r_h) return false;
    double theta_h = std::asin(r_h / len);
    // At a root h̃ ∥ −σN_s, and N_s lies within φ of a.
    return angle_between(c_h, -f.sigma * cone.axis) > theta_h + cone.angle + tol::angle;
}

bool cull_plane_sidedness(const CullFrame& f, const SolverTriangle& t) {
    return !(glm::dot(f.l - t.p0, t.ng) > 0 && glm::dot(f.v - t.p0, t.ng) < 0);
}

} // namespace snell::solver
