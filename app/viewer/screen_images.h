// The images on screen: walter alone, naive alone (toggle) or both side by side (split), each with its own GPU
// renderer; the naive renderer is made when a comparison is first asked for. Edits and resizes reach both, and
// the frame's rendering budget is shared between the images that are shown.
#pragma once

#include "app/viewer/viewer_state.h"
#include "gpu/gpu_renderer.h"

#include <memory>
#include <string>

namespace snell::app {

class ScreenImages {
public:
    /// walter's renderer for `s.scene` with `settings` (the naive one, when made, differs only by its method).
    ScreenImages(gpu::Context& ctx, const ViewerState& s, const RenderSettings& settings);

    gpu::GpuRenderer& main() { return *m_main; }
    const gpu::GpuRenderer& main() const { return *m_main; }
    /// The naive renderer, or null before a comparison was first asked for.
    gpu::GpuRenderer* naive() const { return m_naive.get(); }

    /// Whether walter's (main) and the naive image are on screen. A naive image asked for but not created yet
    /// (it is made later in the frame) counts as one with no samples.
    bool main_on_screen() const;
    bool naive_on_screen() const;
    /// The fewest samples per pixel of the images on screen.
    uint32_t samples_on_screen() const;
    /// "walter 12 spp, naive 10 spp": the images on screen and their samples.
    std::string describe_on_screen() const;

    /// The image on the left (or the whole screen) and the one on the right half in a split (else the same).
    gpu::GpuRenderer& left();
    gpu::GpuRenderer& right();
    /// True in a split with both images.
    bool split() const { return m_s.compare == Compare::split && m_naive; }

    /// Applies the state's method and scene edits (clearing their dirty flags) and makes the naive renderer when
    /// the comparison first needs it.
    void apply_edits(ViewerState& s);
    /// Resizes both accumulations to the swapchain's extent when it changed.
    void resize(int width, int height);
    /// Renders for `budget` seconds, shared between the images on screen.
    void work_for(double budget);
    /// Minimised: keeps refining quietly every image that is shown.
    void work_minimized();

private:
    gpu::Context& m_ctx;
    const ViewerState& m_s;
    RenderSettings m_settings;
    std::unique_ptr<gpu::GpuRenderer> m_main;
    std::unique_ptr<gpu::GpuRenderer> m_naive;  // created when a comparison is first asked for
};

}  // namespace snell::app
