// The effective-distance term D of a refraction connection (method.md §8): irradiance at V from a point light of
// intensity I is E = T·η²·I / D. Flat triangles have a closed form; shading normals need ray differentials with
// the normal's derivatives (Igehy 1999).
#pragma once

#include "solver/boundary_mesh.h"

#include <glm/glm.hpp>

namespace snell::solver {

/// §8.2: D = (d_V + η d_L)·((cos θ_L / cos θ_V)·d_V + (cos θ_V / cos θ_L)·η d_L), unsigned cosines.
double effective_distance_flat(double d_v, double d_l, double cos_l, double cos_v, double eta);

/// §8.3: backward ray differential through the interpolated normals of `t` at the root P (unit w_v, w_l from P).
double effective_distance_ray_differential(const SolverTriangle& t, const glm::dvec3& p, const glm::dvec3& w_v,
                                           const glm::dvec3& w_l, double d_v, double d_l, double eta);

/// §8.4, a light at infinity: D∞ = lim D/d_L² as the light recedes along ω_L with I = E·d_L² (so the irradiance at V
/// is T·η²·E/D∞, E the beam's irradiance). Flat: η²·cos θ_V/cos θ_L (unsigned cosines).
double effective_distance_flat_at_infinity(double cos_l, double cos_v, double eta);

/// §8.4 with shading normals: D∞ = |dω_L(u_1) × dω_L(u_2)|, the ray differential of §8.3 without its d_L-free terms.
double effective_distance_ray_differential_at_infinity(const SolverTriangle& t, const glm::dvec3& p,
                                                       const glm::dvec3& w_v, const glm::dvec3& w_l, double d_v,
                                                       double eta);

}  // namespace snell::solver
