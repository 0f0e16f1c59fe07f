// The scene BVH for the GPU renderer's eye rays and visibility: an SAH binary BVH over every triangle, built on
// the CPU by Embree's rtcBuildBVH into our own node layout (Embree builds, our shaders traverse).
#pragma once

#include "scene/scene.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace snell {

/// One node, depth-first: an inner node's left child directly follows it.
struct BvhNode {
    glm::vec3 lo{0.0f}, hi{0.0f};
    uint32_t a = 0;  ///< inner: left child; leaf: first entry of `Bvh::triangles`
    uint32_t b = 0;  ///< inner: right child; leaf: triangle count
    bool leaf = false;
};

struct Bvh {
    std::vector<BvhNode> nodes;       ///< nodes[0] is the root (an empty scene has one empty leaf)
    std::vector<uint32_t> triangles;  ///< scene triangle indices in leaf order
    uint32_t depth = 0;
};

/// SAH build (Embree 3 rtcBuildBVH, high quality, leaves of at most `max_leaf` triangles).
Bvh build_scene_bvh(const Scene& scene, uint32_t max_leaf = 4);

}  // namespace snell
