// The CPU solver's boundary meshes (solver::build_boundary_mesh, f64) flattened into the GPU solver's arrays
// (shaders/shared/layouts.h): position–normal nodes and solver triangles of every boundary concatenated, child and
// triangle indices offset into the concatenation, and the solver's fields of each medium's GpuMedium.
#pragma once

#include "gpu/vk_resources.h"
#include "scene/scene.h"
#include "solver/scene_analysis.h"
#include "shared/layouts.h"
#include "solver/boundary_mesh.h"

#include <cstdint>
#include <vector>

namespace snell::gpu {

/// Fills `nodes` and `triangles` (cleared first) from `meshes`, one per boundary in any order, and the solver's
/// fields of `media` (resized to scene.media.size() if smaller; indexed like Scene::media): range, flags, η, bound,
/// scale and σ. A medium without a boundary mesh gets an empty range (find_connections returns 0 for it).
/// SNELL_MEDIUM_INNER_VISIBILITY is set from `analysis` (non-convex boundary or occluders inside).
void build_solver_data(const Scene& scene, const SceneAnalysis& analysis,
                       const std::vector<solver::BoundaryMesh>& meshes, std::vector<gpu_layout::GpuPnNode>& nodes,
                       std::vector<gpu_layout::GpuSolverTriangle>& triangles,
                       std::vector<gpu_layout::GpuMedium>& media);

/// The same arrays in one value, with the feature switches the data needs.
struct SolverData {
    std::vector<gpu_layout::GpuPnNode> nodes;
    std::vector<gpu_layout::GpuSolverTriangle> triangles;
    std::vector<gpu_layout::GpuMedium> media;
    bool any_shading = false;        ///< some triangle needs the 2-D solver (SNELL_SPEC_SHADING)
    bool any_flat = false;           ///< some triangle uses the 1-D solver (SNELL_SPEC_FLAT)
    bool any_index_matched = false;  ///< some medium has |η − 1| < ε_η = 1e-4 (f32) (SNELL_SPEC_INDEX_MATCHED)
    uint32_t f32_slivers = 0;  ///< non-sliver triangles (f64 ε_area) that the f32 ε_area = 1e-7 would call slivers;
                               ///< they are still solved, like on the CPU
};

SolverData build_solver_data(const Scene& scene, const std::vector<solver::BoundaryMesh>& meshes);

/// The solver's three specialization constants for `data` (k_shading, k_flat, k_index_matched).
std::vector<SpecConstant> solver_spec_constants(const SolverData& data);

/// One solver triangle in the GPU layout (f32; the bounding radius widened for the rounding of its centre).
gpu_layout::GpuSolverTriangle to_gpu_triangle(const solver::SolverTriangle& t);

/// One tree node in the GPU layout, its child or triangle indices offset by the given amounts.
gpu_layout::GpuPnNode to_gpu_node(const solver::PnNode& n, uint32_t node_offset, uint32_t triangle_offset);

/// ε_η of the f32 solver (method.md §1.6): media closer than this to index matching take straight-line connections.
inline constexpr double k_gpu_index_matched = 1e-4;

}  // namespace snell::gpu
