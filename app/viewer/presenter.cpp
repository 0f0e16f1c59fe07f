// Presents the accumulations (presenter.h).
#include "app/viewer/presenter.h"

#include "app/viewer/display_rows.h"
#include "core/image.h"
#include "spirv/present.h"

#include <algorithm>
#include <vector>

namespace snell::app {

Presenter::Presenter(gpu::Context& ctx, VulkanWindow& vw)
    : m_ctx(ctx), m_vw(vw), m_present(ctx, spirv::present.data, spirv::present.size, gpu_layout::SNELL_PRESENT_BINDINGS,
                                      uint32_t(sizeof(gpu_layout::GpuPresentPush))) {}

void Presenter::ensure_pixels() {
    size_t bytes = size_t(m_vw.extent().width) * m_vw.extent().height * 4;
    if (!m_pixels || m_pixels->size() < bytes)
        m_pixels = std::make_unique<gpu::Buffer>(m_ctx, std::max<size_t>(bytes, 16));
    size_t row_bytes = size_t(m_vw.extent().height) * 4;
    if (!m_rows_a || m_rows_a->size() < row_bytes) {
        m_rows_a = std::make_unique<gpu::Buffer>(m_ctx, std::max<size_t>(row_bytes, 16));
        m_rows_b = std::make_unique<gpu::Buffer>(m_ctx, std::max<size_t>(row_bytes, 16));
    }
}

void Presenter::upload_rows(gpu::GpuRenderer& left, gpu::GpuRenderer& right) {
    auto row_map = [&](gpu::GpuRenderer& r) {
        std::vector<uint32_t> map = nearest_finished_rows(r.finished_rows(), uint32_t(r.height()));
        while (map.empty()) {
            r.work_for(0.0);
            map = nearest_finished_rows(r.finished_rows(), uint32_t(r.height()));
        }
        return map;
    };
    m_rows_a->upload(row_map(left));
    m_rows_b->upload(row_map(right));
}

void Presenter::prepare(const gpu::GpuRenderer& left, const gpu::GpuRenderer& right, bool split_screen,
                        const ViewerState& s) {
    VkExtent2D ext = m_vw.extent();
    m_present.bind({&left.mean_buffer(), &right.mean_buffer(), m_pixels.get(), m_rows_a.get(), m_rows_b.get()});
    uint32_t split = split_screen ? ext.width / 2 : ext.width;
    m_push.size = glm::uvec4(ext.width, ext.height, split, uint32_t(s.mapper));  // SNELL_TONEMAP_*
    glm::dvec2 marker(-1.0);
    if (!s.scene.lights.empty()) {
        // A light at infinity is marked in its direction from the focal point (CameraControl::light_marker).
        const Light& l = s.scene.lights[0];
        const glm::dvec3 at = l.at_infinity() ? s.control->light_marker(l.direction) : l.position;
        if (!s.control->project(at, int(ext.width), int(ext.height), marker)) marker = glm::dvec2(-1.0);
    }
    m_push.params = glm::vec4(s.exposure, float(marker.x), float(marker.y), 6.0f);
    m_push.format = glm::uvec4(m_vw.bgra() ? 1u : 0u, 0, 0, 0);
}

void Presenter::record(VkCommandBuffer cb) const {
    VkExtent2D ext = m_vw.extent();
    m_present.record(cb, &m_push, (ext.width + 15) / 16, (ext.height + 15) / 16);
    gpu::compute_barrier(cb);
}

void Presenter::write_png(const std::string& path) const {
    std::vector<uint32_t> px(size_t(m_vw.extent().width) * m_vw.extent().height);
    m_pixels->download(px.data(), px.size() * 4);
    std::vector<unsigned char> rgb(3 * px.size());
    for (size_t i = 0; i < px.size(); ++i) {
        uint32_t v = px[i];
        unsigned char c0 = v & 255u, c1 = (v >> 8) & 255u, c2 = (v >> 16) & 255u;
        rgb[3 * i] = m_vw.bgra() ? c2 : c0, rgb[3 * i + 1] = c1, rgb[3 * i + 2] = m_vw.bgra() ? c0 : c2;
    }
    write_png8(path, int(m_vw.extent().width), int(m_vw.extent().height), rgb);
}

}  // namespace snell::app
