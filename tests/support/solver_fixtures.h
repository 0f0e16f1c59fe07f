// Test support for the solver: in-memory boundary meshes (icospheres, bumpy spheres, single triangles), and the
// independent ground truth used against the solver: exhaustive seeding refined by Newton.
#pragma once

#include "scene/scene.h"
#include "solver/boundary_mesh.h"
#include "solver/triangle_solve.h"

#include <functional>
#include <vector>

namespace snell::test {

/// A scene holding one closed medium boundary with the given geometry (no loader validation).
Scene boundary_scene(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                     const std::vector<glm::uvec3>& triangles, double eta);

/// Geodesic sphere: the icosahedron with each face split into n×n triangles (20·n² triangles), projected to
/// radius r(direction) with analytic or area-weighted normals. `radius` defaults to a unit sphere.
Scene geodesic_sphere_scene(int n, double eta, bool smooth_normals,
                            const std::function<double(const glm::dvec3&)>& radius = {});

/// The W09 bumpy sphere analogue: 9680 triangles (n = 22), radius 9.33–10.62, area-weighted normals.
Scene bumpy_sphere_scene(double eta = 1.5);
double bumpy_radius(const glm::dvec3& dir);

/// One solver triangle from corner positions and (optionally) vertex normals; ownership of all edges/vertices.
solver::SolverTriangle make_triangle(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                     const glm::dvec3* n0 = nullptr, const glm::dvec3* n1 = nullptr,
                                     const glm::dvec3* n2 = nullptr);

/// Ground truth for one triangle: damped GN from the centroids of a grid×grid subdivision (grid² seeds), accepted
/// by §4.7 tests 1–3 and an inside test with zero band, de-duplicated within `dedupe`.
std::vector<glm::dvec3> exhaustive_roots(const solver::SolverTriangle& t, const solver::TriangleQuery& q, int grid,
                                         double dedupe);

solver::TriangleQuery make_query(const glm::dvec3& v, const glm::dvec3& l, double eta, double scale = 1.0);

} // namespace snell::test
