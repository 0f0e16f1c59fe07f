// The scene as the GPU sees it: flat arrays in the shared layouts (shaders/shared/layouts.h), built on the CPU
// (the scene BVH by Embree's builder, the position–normal trees by the solver) and uploaded once.
#pragma once

#include "gpu/bvh.h"
#include "scene/scene.h"
#include "solver/scene_analysis.h"
#include "shared/layouts.h"
#include "solver/boundary_mesh.h"

#include <vector>

namespace snell::gpu {

using namespace snell::gpu_layout;

struct GpuSceneData {
    std::vector<GpuBvhNode> bvh;
    std::vector<GpuTriangle> triangles;       ///< in BVH leaf order
    std::vector<GpuTriangleNormals> normals;  ///< same order
    std::vector<GpuMaterial> materials;
    std::vector<GpuMedium> media;
    std::vector<GpuLight> lights;
    std::vector<GpuPnNode> pn_nodes;
    std::vector<GpuSolverTriangle> solver_triangles;
    SceneAnalysis analysis;
    double scale = 1.0;  ///< scene bounding-box diagonal
    uint32_t bvh_depth = 0;
};

GpuSceneData build_gpu_scene(const Scene& scene, const std::vector<solver::BoundaryMesh>& meshes);

/// Refreshes the light and medium entries after an edit (the viewer's light drag and medium sliders).
void update_gpu_lights_and_media(const Scene& scene, GpuSceneData& data);

}  // namespace snell::gpu
