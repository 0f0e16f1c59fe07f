// Light points, visibility through thin panes and direct light outside media on the CPU (light_paths.h).
#include "cpu/light_paths.h"

#include "core/math.h"
#include "core/optics.h"
#include "core/sampling.h"
#include "cpu/thin_pane.h"

#include <algorithm>
#include <cmath>

namespace snell::cpu {

using glm::dvec3;

dvec3 sphere_radiance(const Light& l) { return l.intensity / (k_pi * l.radius * l.radius); }

LightPoint sample_light(const Light& l, const dvec3& bound_center, double bound_radius, Rng& rng) {
    LightPoint p;
    double u0 = rng.next_double(), u1 = rng.next_double();
    if (l.at_infinity()) {
        p.y = -l.direction;
        p.weight = l.intensity;
        p.at_infinity = true;
        return p;
    }
    if (!(l.radius > 0)) {
        p.y = l.position;
        p.weight = l.intensity;
        if (l.type == LightType::spot) p.spot = &l;
        return p;
    }
    dvec3 to_b = bound_center - l.position;
    double b = glm::length(to_b);
    double c0 = b > 0 ? std::max(-1.0, (l.radius - bound_radius) / b) : -1.0;
    dvec3 axis = b > 0 ? to_b / b : dvec3(0, 0, 1);
    p.n = sample_uniform_cap(axis, c0, u0, u1);
    p.y = l.position + l.radius * p.n;
    double pdf_area = 1.0 / (2.0 * k_pi * l.radius * l.radius * (1.0 - c0));
    p.weight = sphere_radiance(l) / pdf_area;
    p.sphere = true;
    return p;
}

dvec3 intensity_towards(const LightPoint& lp, const dvec3& p) {
    if (lp.spot) return lp.weight * spot_falloff(*lp.spot, glm::normalize(p - lp.y));
    if (!lp.sphere) return lp.weight;
    return lp.weight * std::max(0.0, glm::dot(lp.n, glm::normalize(p - lp.y)));
}

double visibility(const TransportContext& c, const dvec3& origin, const dvec3& w, double tnear, double tfar) {
    if (!c.panes) return c.embree->occluded(origin, w, tnear, tfar) ? 0.0 : 1.0;
    return pane_visibility(*c.embree, *c.scene, origin, w, tnear, tfar, c.ray_eps);
}

double ray_visibility(const TransportContext& c, const dvec3& a, const dvec3& w) {
    return visibility(c, a, w, c.ray_eps, 1e30);
}

double segment_visibility(const TransportContext& c, const dvec3& a, const dvec3& b) {
    dvec3 d = b - a;
    double len = glm::length(d);
    if (len <= 2 * c.ray_eps) return 1.0;
    return visibility(c, a, d / len, c.ray_eps, len - c.ray_eps);
}

bool segment_clear(const TransportContext& c, const dvec3& a, const dvec3& b) {
    dvec3 d = b - a;
    double len = glm::length(d);
    if (len <= 2 * c.ray_eps) return true;
    return !c.embree->occluded(a, d / len, c.ray_eps, len - c.ray_eps);
}

double light_visibility(const TransportContext& c, const dvec3& a, const LightPoint& lp) {
    return lp.at_infinity ? ray_visibility(c, a, lp.y) : segment_visibility(c, a, lp.y);
}

double ray_sphere(const dvec3& o, const dvec3& d, const dvec3& center, double radius) {
    dvec3 oc = o - center;
    double b = glm::dot(oc, d), cc = glm::dot(oc, oc) - radius * radius;
    double disc = b * b - cc;
    if (disc < 0) return -1;
    double s = std::sqrt(disc);
    double t = -b - s;
    if (t > 0) return t;
    t = -b + s;
    return t > 0 ? t : -1;
}

dvec3 direct_outside(const TransportContext& c, const dvec3& x, const dvec3& n, const dvec3& albedo, Rng& rng) {
    dvec3 sum(0.0);
    for (const Light& l : c.scene->lights) {
        double u0 = rng.next_double(), u1 = rng.next_double();
        if (l.at_infinity()) {
            const dvec3 w = -l.direction;
            double cos = glm::dot(n, w);
            double vis = cos > 0 ? ray_visibility(c, x, w) : 0.0;
            if (vis == 0.0) continue;
            sum += vis * albedo * k_inv_pi * l.intensity * cos;
            continue;
        }
        dvec3 to_c = l.position - x;
        double dist = glm::length(to_c);
        if (!(l.radius > 0)) {
            dvec3 w = to_c / dist;
            double cos = glm::dot(n, w);
            double vis = cos > 0 ? segment_visibility(c, x, l.position) : 0.0;
            if (vis == 0.0) continue;
            sum += vis * albedo * k_inv_pi * l.intensity * spot_falloff(l, -w) * cos / (dist * dist);
            continue;
        }
        if (dist <= l.radius) continue;
        // Uniform in the cone the sphere subtends: pdf 1/(2π(1 − cos_max)).
        double cos_max = std::sqrt(std::max(0.0, 1.0 - (l.radius / dist) * (l.radius / dist)));
        dvec3 w = sample_uniform_cap(to_c / dist, cos_max, u0, u1);
        double cos = glm::dot(n, w);
        if (cos <= 0) continue;
        double t = ray_sphere(x, w, l.position, l.radius);
        double vis = t > 0 ? visibility(c, x, w, c.ray_eps, t) : 0.0;
        if (vis == 0.0) continue;
        sum += vis * albedo * k_inv_pi * sphere_radiance(l) * cos * (2.0 * k_pi * (1.0 - cos_max));
    }
    return sum;
}

}  // namespace snell::cpu
