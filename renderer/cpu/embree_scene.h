// The CPU reference's ray queries: every scene triangle in one Embree 3 scene (the only code that includes
// <embree3/rtcore.h>). Closest hit and occlusion along segments, thread-safe.
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>
#include <memory>

namespace snell::cpu {

struct Hit {
    bool hit = false;
    double t = 0;
    uint32_t triangle = 0;
    double u = 0, v = 0;  ///< barycentrics: P = (1 − u − v)·p0 + u·p1 + v·p2
};

class EmbreeScene {
public:
    explicit EmbreeScene(const Scene& scene);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Closest hit of the ray origin + t·dir with t in (tnear, tfar).
    Hit intersect(const glm::dvec3& origin, const glm::dvec3& dir, double tnear, double tfar) const;
    /// True when anything lies on the ray for t in (tnear, tfar).
    bool occluded(const glm::dvec3& origin, const glm::dvec3& dir, double tnear, double tfar) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace snell::cpu
