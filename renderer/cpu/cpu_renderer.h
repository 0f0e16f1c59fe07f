// The Embree CPU reference renderer: transport.md estimated exactly, multithreaded over pixels, deterministic for a
// given seed whatever the thread count (counter-based RNG keyed on pixel, sample and dimension).
#pragma once

#include "scene/scene.h"
#include "settings/render_settings.h"

#include <atomic>
#include <memory>
#include <string>

namespace snell::cpu {

class CpuRenderer {
public:
    /// Builds the Embree scene and one position–normal tree per boundary. Throws snell::Error when the method
    /// cannot run on this scene (pathtrace without a sphere light). An `automatic` volume estimator is resolved
    /// here by a pilot render (cpu/volume_choice.h).
    CpuRenderer(const Scene& scene, const RenderSettings& settings);
    ~CpuRenderer();

    /// The settings rendered: those given, with an `automatic` volume estimator resolved (and `volume_choice` set).
    const RenderSettings& settings() const;
    /// What renders, e.g. "cpu (Embree 3, 2 threads)" (RenderResult::device).
    std::string device_name() const;

    /// Renders settings.spp passes (one sample per pixel each); stops early after a pass when `cancel` is set or
    /// the time limit is crossed, returning the completed passes only.
    RenderResult render(const ProgressFn& progress = {}, const std::atomic<bool>* cancel = nullptr);

    /// The radiance estimate of one eye sample (pixel (x, y), sample index s): exposed for tests.
    glm::dvec3 sample(int x, int y, uint32_t s, RenderStats& stats) const;

private:
    void resolve_volume_estimator_by_pilot();
    unsigned thread_count() const;
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace snell::cpu
