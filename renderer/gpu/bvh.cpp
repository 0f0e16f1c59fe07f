// Scene BVH build through Embree's generic builder (rtcBuildBVH: this file uses only the builder API, never
// Embree's ray tracing, which stays in renderer/cpu). Embree's nodes are temporary; the result is flattened into
// our depth-first layout.
#include "gpu/bvh.h"

#include "core/error.h"

#include <algorithm>
#include <embree3/rtcore.h>  // rtcore_builder.h is not self-contained; only the builder API is used here
#include <functional>
#include <mutex>

namespace snell {

namespace {

struct TmpNode {
    bool leaf = false;
    glm::vec3 lo[2], hi[2];
    TmpNode* child[2] = {nullptr, nullptr};
    std::vector<uint32_t>* prims = nullptr;  ///< leaf triangles (owned by the builder's leaf list)
};

struct BuildState {
    std::vector<std::vector<uint32_t>*> leaves;
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int, void*) {
    void* mem = rtcThreadLocalAlloc(alloc, sizeof(TmpNode), 16);
    return new (mem) TmpNode();
}

void set_children(void* node, void** children, unsigned int count, void*) {
    auto* n = static_cast<TmpNode*>(node);
    for (unsigned i = 0; i < count && i < 2; ++i) n->child[i] = static_cast<TmpNode*>(children[i]);
}

void set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
    auto* n = static_cast<TmpNode*>(node);
    for (unsigned i = 0; i < count && i < 2; ++i) {
        n->lo[i] = {bounds[i]->lower_x, bounds[i]->lower_y, bounds[i]->lower_z};
        n->hi[i] = {bounds[i]->upper_x, bounds[i]->upper_y, bounds[i]->upper_z};
    }
}

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void* user) {
    void* mem = rtcThreadLocalAlloc(alloc, sizeof(TmpNode), 16);
    auto* n = new (mem) TmpNode();
    n->leaf = true;
    n->prims = new std::vector<uint32_t>();
    for (size_t i = 0; i < count; ++i) n->prims->push_back(prims[i].primID);
    // Leaves are created from several builder threads.
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    static_cast<BuildState*>(user)->leaves.push_back(n->prims);
    return n;
}

}  // namespace

Bvh build_scene_bvh(const Scene& scene, uint32_t max_leaf) {
    Bvh out;
    if (scene.triangles.empty()) {
        out.nodes.push_back({glm::vec3(0.0f), glm::vec3(0.0f), 0, 0, true});
        return out;
    }
    RTCDevice device = rtcNewDevice("verbose=0");
    if (!device) throw Error("Embree: cannot create a device for the BVH build");
    std::vector<RTCBuildPrimitive> prims(scene.triangles.size());
    for (uint32_t t = 0; t < scene.triangles.size(); ++t) {
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (int k = 0; k < 3; ++k)
            lo = glm::min(lo, scene.positions[scene.triangles[t][k]]),
            hi = glm::max(hi, scene.positions[scene.triangles[t][k]]);
        prims[t] = {lo.x, lo.y, lo.z, 0u, hi.x, hi.y, hi.z, t};
    }
    RTCBVH bvh = rtcNewBVH(device);
    BuildState state;
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_HIGH;
    args.maxBranchingFactor = 2;
    args.maxDepth = 48;  // the GPU traversal stack holds 64 entries
    args.maxLeafSize = max_leaf;
    args.bvh = bvh;
    args.primitives = prims.data();
    args.primitiveCount = prims.size();
    args.primitiveArrayCapacity = prims.size();
    args.createNode = create_node;
    args.setNodeChildren = set_children;
    args.setNodeBounds = set_bounds;
    args.createLeaf = create_leaf;
    args.userPtr = &state;
    auto* root = static_cast<TmpNode*>(rtcBuildBVH(&args));
    if (!root) {
        rtcReleaseBVH(bvh);
        rtcReleaseDevice(device);
        throw Error("Embree: BVH build failed");
    }
    // Flatten depth-first; a single-leaf root gets the scene bounds.
    std::function<uint32_t(const TmpNode*, glm::vec3, glm::vec3, uint32_t)> flatten =
        [&](const TmpNode* n, glm::vec3 lo, glm::vec3 hi, uint32_t depth) {
            uint32_t id = uint32_t(out.nodes.size());
            out.nodes.push_back({lo, hi, 0, 0, n->leaf});
            out.depth = std::max(out.depth, depth);
            if (n->leaf) {
                out.nodes[id].a = uint32_t(out.triangles.size());
                out.nodes[id].b = uint32_t(n->prims->size());
                out.triangles.insert(out.triangles.end(), n->prims->begin(), n->prims->end());
                return id;
            }
            uint32_t l = flatten(n->child[0], n->lo[0], n->hi[0], depth + 1);
            uint32_t r = flatten(n->child[1], n->lo[1], n->hi[1], depth + 1);
            out.nodes[id].a = l, out.nodes[id].b = r;
            return id;
        };
    Bounds3 b = triangle_bounds(scene, 0, uint32_t(scene.triangles.size()));
    flatten(root, glm::vec3(b.lo), glm::vec3(b.hi), 0);
    for (auto* v : state.leaves) delete v;
    rtcReleaseBVH(bvh);
    rtcReleaseDevice(device);
    return out;
}

}  // namespace snell
