// A rigorous, cheap test that a (sub)triangle holds no refraction root: a first-order Taylor model of the
// normalisation-free residual K = h̃ × Ñ with an analytic bound on its remainder. It runs before any Gauss–Newton
// (and before Krawczyk): a triangle it excludes cannot return a root, so skipping it changes no result.
#pragma once

#include "solver/triangle_solve.h"

namespace snell::solver {

/// The query-independent sizes the models below need, of the whole triangle (computed once per triangle solve).
struct TriangleShape {
    double twice_area = 0, longest = 0;  ///< |e1 × e2| and the longest edge
    double e_op = 0,
           n_op = 0;  ///< (|e1|² + |e2|²)^½ and (|N1 − N0|² + |N2 − N0|²)^½: bounds of ‖[e1 e2]‖, ‖[N1−N0 N2−N0]‖
    double rho_uv = 0, rho_w = 0, rho_n = 0;  ///< largest distance from the centroid to a corner: in (u, v), world, Ñ
};
TriangleShape triangle_shape(const SolverTriangle& t);

/// True when no point of the sub-triangle `s` (parent barycentrics of `t`), nor of the half-open edge band around it
/// that inside_owned may accept (β = band_width at any of its points), can be a root that accept_root accepts
/// (|H + σN_s| below residual_tolerance): K(P) = h̃(P) × Ñ(P), which is (η + 1)·τ small at such a root, is bounded
/// away from zero over the whole set. `q` is the query as solve_triangle sees it (V pushed under the plane).
/// False says nothing (the test is one-sided). Cost: about one Gauss–Newton iteration.
bool excludes_roots(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s);
/// The same with the triangle's shape computed once by the caller (s: the triangle or a split4 descendant, whose radii
/// are the triangle's times 2^−depth; any other sub-triangle has its radii measured).
bool excludes_roots(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, const TriangleShape& shape);

/// True when the sub-triangle (and its edge band) holds at most one root: the Jacobian of K at the centroid is
/// further from singular than it can vary over the set, so K is one-to-one there (root_exclusion.cpp). A root found
/// inside then needs no second Gauss–Newton run to look for another.
bool at_most_one_root(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s);
bool at_most_one_root(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s,
                      const TriangleShape& shape);

}  // namespace snell::solver
