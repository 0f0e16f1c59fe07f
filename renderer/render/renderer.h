// One interface above the CPU reference and the Vulkan renderer: a whole render of a scene with progress and
// cancellation, the settings checked once (settings_problem) and the same RenderResult, whichever backend runs it.
// The viewer drives the Vulkan renderer's accumulation API directly (gpu/gpu_renderer.h); everything that renders a
// fixed number of samples goes through here.
#pragma once

#include "gpu/vk_context.h"
#include "scene/scene.h"
#include "settings/render_settings.h"

#include <atomic>
#include <memory>
#include <string>

namespace snell {

class Renderer {
public:
    virtual ~Renderer() = default;
    /// The settings rendered: those given, with an `auto` volume estimator resolved (and `volume_choice` set).
    virtual const RenderSettings& settings() const = 0;
    /// What renders: "cpu (Embree 3, N threads)" or the Vulkan device's name (RenderResult::device).
    virtual std::string device_name() const = 0;
    /// settings().spp samples per pixel; stops after a pass when `cancel` is set or the time limit is crossed,
    /// returning the completed passes only.
    virtual RenderResult render(const ProgressFn& progress = {}, const std::atomic<bool>* cancel = nullptr) = 0;
};

/// A renderer of `scene` for `backend`. Throws snell::Error with the one-line reason when the settings cannot run
/// there (settings_problem) or no Vulkan device is usable; an `auto` volume estimator is resolved by the CPU's pilot
/// render for both backends, so both make the same choice. `vulkan` picks the device (ignored for the CPU).
std::unique_ptr<Renderer> make_renderer(Backend backend, const Scene& scene, const RenderSettings& settings,
                                        const gpu::ContextOptions& vulkan = {});

}  // namespace snell
