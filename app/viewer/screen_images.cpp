// The images on screen and their renderers (screen_images.h).
#include "app/viewer/screen_images.h"

#include <algorithm>
#include <cstdint>

namespace snell::app {

ScreenImages::ScreenImages(gpu::Context& ctx, const ViewerState& s, const RenderSettings& settings)
    : m_ctx(ctx), m_s(s), m_settings(settings), m_main(std::make_unique<gpu::GpuRenderer>(ctx, s.scene, settings)) {}

bool ScreenImages::naive_on_screen() const {
    return m_s.compare == Compare::split || (m_s.compare == Compare::toggle && m_s.show_naive);
}

bool ScreenImages::main_on_screen() const { return !(m_s.compare == Compare::toggle && m_s.show_naive); }

uint32_t ScreenImages::samples_on_screen() const {
    uint32_t n = main_on_screen() ? m_main->samples() : UINT32_MAX;
    if (naive_on_screen()) n = std::min(n, m_naive ? m_naive->samples() : 0u);
    return n;
}

std::string ScreenImages::describe_on_screen() const {
    std::string d;
    if (main_on_screen()) d += std::string(method_name(m_s.method)) + " " + std::to_string(m_main->samples()) + " spp";
    if (naive_on_screen())
        d += std::string(d.empty() ? "" : ", ") + "naive " + std::to_string(m_naive ? m_naive->samples() : 0u) + " spp";
    return d;
}

gpu::GpuRenderer& ScreenImages::left() {
    return (m_s.compare == Compare::toggle && m_s.show_naive && m_naive) ? *m_naive : *m_main;
}

gpu::GpuRenderer& ScreenImages::right() { return (m_s.compare == Compare::split && m_naive) ? *m_naive : left(); }

void ScreenImages::apply_edits(ViewerState& s) {
    if (s.method_dirty) {
        m_main->set_method(s.method);
        s.method_dirty = false;
    }
    if (s.scene_dirty) {
        s.scene.camera = s.control->camera();
        m_main->update_scene(s.scene);
        if (m_naive) m_naive->update_scene(s.scene);
        s.scene_dirty = false;
    }
    bool want_naive = s.compare == Compare::split || (s.compare == Compare::toggle && s.show_naive);
    if (want_naive && !m_naive) {
        RenderSettings nr = m_settings;
        nr.method = Method::naive;
        nr.width = m_main->width(), nr.height = m_main->height();
        m_naive = std::make_unique<gpu::GpuRenderer>(m_ctx, s.scene, nr);
    }
}

void ScreenImages::resize(int width, int height) {
    if (width != m_main->width() || height != m_main->height()) {
        m_main->resize(width, height);
        if (m_naive) m_naive->resize(width, height);
    }
}

void ScreenImages::work_for(double budget) {
    if (m_s.compare == Compare::split && m_naive) {
        m_main->work_for(0.5 * budget);
        m_naive->work_for(0.5 * budget);
    } else if (m_s.compare == Compare::toggle && m_s.show_naive && m_naive) {
        m_naive->work_for(budget);
    } else {
        m_main->work_for(budget);
    }
}

void ScreenImages::work_minimized() {
    if (main_on_screen()) m_main->work_for(0.01);
    if (naive_on_screen() && m_naive) m_naive->work_for(0.01);
}

}  // namespace snell::app
