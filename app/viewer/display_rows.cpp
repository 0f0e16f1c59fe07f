// The nearest finished row of every screen row: two sweeps over the rows, O(height).
#include "app/viewer/display_rows.h"

#include <limits>

namespace snell::app {

std::vector<uint32_t> nearest_finished_rows(const std::vector<uint32_t>& finished, uint32_t height) {
    constexpr uint32_t k_none = std::numeric_limits<uint32_t>::max();
    std::vector<uint32_t> above(height, k_none), out;
    std::vector<bool> done(height, false);
    bool any = false;
    for (uint32_t r : finished)
        if (r < height) done[r] = true, any = true;
    if (!any) return out;
    // The nearest finished row at or above each row (top to bottom), then at or below it (bottom to top).
    for (uint32_t y = 0, last = k_none; y < height; ++y) {
        if (done[y]) last = y;
        above[y] = last;
    }
    out.assign(height, k_none);
    for (uint32_t y = height, next = k_none; y-- > 0;) {
        if (done[y]) next = y;
        const uint32_t a = above[y];
        if (a == k_none) out[y] = next;
        else if (next == k_none) out[y] = a;
        else out[y] = (y - a <= next - y) ? a : next;
    }
    return out;
}

}  // namespace snell::app
