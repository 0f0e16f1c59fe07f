// Which accumulation row the viewer shows on each screen row, so that no frame shows a row not yet rendered.
//
// After a restart (a camera, light or parameter change, a resize, a new comparison image) the first pass fills the
// image a dispatch at a time, in the pass order of shaders/shared/layouts.h, whose consecutive rows lie far apart.
// Until it completes, a row not yet rendered holds zeros (black) or the previous view; the viewer shows instead the
// nearest finished row, so each frame is a coarse but complete picture that sharpens as rows arrive.
#pragma once

#include <cstdint>
#include <vector>

namespace snell::app {

/// For each of `height` screen rows, the row of `finished` (image rows that hold a sample of the current
/// accumulation, any order) nearest to it, the upper one on a tie; the identity when every row is finished.
/// Empty when `finished` is: there is nothing to show yet. Rows of `finished` at or past `height` are ignored.
std::vector<uint32_t> nearest_finished_rows(const std::vector<uint32_t>& finished, uint32_t height);

}  // namespace snell::app
