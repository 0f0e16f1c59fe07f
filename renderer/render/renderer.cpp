// The two backends behind render/renderer.h's interface.
#include "render/renderer.h"

#include "core/error.h"
#include "cpu/cpu_renderer.h"
#include "cpu/volume_choice.h"
#include "gpu/gpu_renderer.h"

namespace snell {

namespace {

class CpuBackend final : public Renderer {
public:
    CpuBackend(const Scene& scene, const RenderSettings& settings) : m_renderer(scene, settings) {}
    const RenderSettings& settings() const override { return m_renderer.settings(); }
    std::string device_name() const override { return m_renderer.device_name(); }
    RenderResult render(const ProgressFn& progress, const std::atomic<bool>* cancel) override {
        return m_renderer.render(progress, cancel);
    }

private:
    cpu::CpuRenderer m_renderer;
};

class VulkanBackend final : public Renderer {
public:
    VulkanBackend(const Scene& scene, const RenderSettings& resolved, const gpu::ContextOptions& options)
        : m_settings(resolved), m_renderer(scene, resolved, options) {
        m_settings.curve_search = false;  // the CPU's alone (docs/volume_estimator.md): what ran is reported
    }
    const RenderSettings& settings() const override { return m_settings; }
    std::string device_name() const override { return m_renderer.device_name(); }
    RenderResult render(const ProgressFn& progress, const std::atomic<bool>* cancel) override {
        return m_renderer.render(progress, cancel);
    }

private:
    RenderSettings m_settings;
    gpu::GpuRenderer m_renderer;
};

}  // namespace

std::unique_ptr<Renderer> make_renderer(Backend backend, const Scene& scene, const RenderSettings& settings,
                                        const gpu::ContextOptions& vulkan) {
    if (backend == Backend::cpu) return std::make_unique<CpuBackend>(scene, settings);
    // The check before the pilot: a setting Vulkan cannot run is refused without first rendering on the CPU.
    RenderSettings unresolved = settings;
    if (unresolved.volume_estimator == VolumeEstimator::automatic)
        unresolved.volume_estimator = VolumeEstimator::sample;  // the pilot's choice is checked again below
    if (std::string why = settings_problem(scene, unresolved, Backend::vulkan); !why.empty()) throw Error(why);
    return std::make_unique<VulkanBackend>(scene, cpu::resolve_volume_estimator(scene, settings), vulkan);
}

}  // namespace snell
