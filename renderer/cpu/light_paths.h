// The light end of the CPU reference's paths (transport.cpp): a point chosen on a light for one receiver query, the
// intensity it sends towards a boundary point, the visibility of the ray to it (thin panes pass t·(1 − F) each),
// and ordinary direct light on opaque surfaces outside media.
#pragma once

#include "core/rng.h"
#include "cpu/transport.h"

#include <glm/glm.hpp>

namespace snell::cpu {

/// A point chosen on a light for one receiver query.
struct LightPoint {
    glm::dvec3 y{0.0};       ///< the point (the light's centre for point lights); for a light at infinity the unit ω_L
                             ///< towards it (−direction of travel)
    glm::dvec3 n{0.0};       ///< outward sphere normal at y (sphere lights)
    glm::dvec3 weight{0.0};  ///< point, spot: I; sphere: L_e / pdf_A (multiply by max(0, n·unit(P − y)) per root);
                             ///< directional: the beam's irradiance E
    bool sphere = false;
    bool at_infinity = false;
    const Light* spot = nullptr;  ///< a spot light: its falloff applies to the direction P − y of each root
};

/// A sphere light's radiance I/(π r²).
glm::dvec3 sphere_radiance(const Light& l);

/// §9.7: for a sphere light, a point uniform in area over the cap visible from the bounding sphere (B, R_B) of the
/// receiver's medium; points outside it face away from every possible boundary point. Two random numbers always.
LightPoint sample_light(const Light& l, const glm::dvec3& bound_center, double bound_radius, Rng& rng);

/// Intensity towards the boundary point P of one root (§9.7: the cosine faces P, not V); a spot light's falloff
/// likewise applies to the direction in which the light leaves towards P (the path bends there).
glm::dvec3 intensity_towards(const LightPoint& lp, const glm::dvec3& p);

/// The fraction of light that travels the ray origin + t·w (unit w), t in (tnear, tfar), towards the light: 1 or 0
/// (anything blocks it) in a scene without thin panes, else t·(1 − F) per pane crossed (thin_pane.h).
double visibility(const TransportContext& c, const glm::dvec3& origin, const glm::dvec3& w, double tnear, double tfar);

/// Visibility along the ray from a towards a light at infinity (unit direction w).
double ray_visibility(const TransportContext& c, const glm::dvec3& a, const glm::dvec3& w);

/// Visibility of the segment from a to b, shortened by ray_eps at both ends.
double segment_visibility(const TransportContext& c, const glm::dvec3& a, const glm::dvec3& b);

/// Nothing at all between a and b, shortened by ray_eps at both ends (the inner leg V→P of a connection: panes are
/// never inside a medium).
bool segment_clear(const TransportContext& c, const glm::dvec3& a, const glm::dvec3& b);

/// Visibility from a to the light point: the segment to y, or the ray along ω_L = y for a light at infinity.
double light_visibility(const TransportContext& c, const glm::dvec3& a, const LightPoint& lp);

/// First intersection t > 0 of the ray with a sphere, or −1.
double ray_sphere(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& center, double radius);

/// Direct light from every light on a Lambertian surface outside media at x (normal n facing the viewer) with its
/// shadow rays (thin panes on them pass t·(1 − F); medium boundaries block them: no caustics, transport.md §5).
glm::dvec3 direct_outside(const TransportContext& c, const glm::dvec3& x, const glm::dvec3& n, const glm::dvec3& albedo,
                          Rng& rng);

}  // namespace snell::cpu
