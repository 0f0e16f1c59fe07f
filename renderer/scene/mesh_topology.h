// Topology and containment checks on triangle meshes: welding, closedness, orientation, point-in-mesh.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace snell {

/// Result of checking that a triangle set bounds a volume.
struct ShellReport {
    uint32_t open_edges = 0;         ///< undirected edges used by only one triangle
    uint32_t nonmanifold_edges = 0;  ///< undirected edges used by three or more triangles
    uint32_t misoriented_edges = 0;  ///< edges whose two triangles traverse them in the same direction
    uint32_t components = 0;         ///< connected shells (through shared welded edges)
    double signed_volume = 0.0;      ///< Σ det(p0,p1,p2)/6; > 0 for outward (counter-clockwise from outside)
    bool closed() const { return open_edges == 0 && nonmanifold_edges == 0; }
    bool consistently_oriented() const { return misoriented_edges == 0; }
};

/// Welds positions closer than `tolerance` (spatial hash) and returns one representative id per input vertex.
std::vector<uint32_t> weld_positions(const std::vector<glm::dvec3>& positions, double tolerance);

/// Checks closedness and orientation of `triangles` (indices into `positions`) after welding with `tolerance`.
ShellReport check_shell(const std::vector<glm::dvec3>& positions, const std::vector<glm::uvec3>& triangles,
                        double tolerance);

/// Ray-parity containment test: is p strictly inside the closed mesh? Casts rays in several fixed directions
/// and takes the majority, so rays grazing an edge or vertex cannot flip the answer.
bool point_inside_mesh(const glm::dvec3& p, const std::vector<glm::dvec3>& positions,
                       const std::vector<glm::uvec3>& triangles);

/// Unsigned distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5).
double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

}  // namespace snell
