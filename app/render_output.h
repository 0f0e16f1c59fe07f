// Writing a render's outputs: the image (.exr with metadata, .png tone-mapped, .pfm), the variance image and the
// --stats JSON. Every file is written atomically (core/image.h).
#pragma once

#include "settings/render_settings.h"

#include <map>
#include <string>

namespace snell::app {

/// The metadata every output carries: spp, seed, method, backend, device, time, scene, size, clamp report.
std::map<std::string, std::string> render_metadata(const RenderSettings& settings, const RenderResult& result,
                                                   const std::string& scene_path, const std::string& backend);

/// The --stats document (JSON object, one key per counter).
std::string stats_json(const RenderSettings& settings, const RenderResult& result, const std::string& scene_path,
                       const std::string& backend);

}  // namespace snell::app
