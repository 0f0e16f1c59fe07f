// The rendering options shared by `render`, `view` and `bench`: declared once, parsed and validated once.
#pragma once

#include "app/cli.h"
#include "scene/gltf_loader.h"
#include "scene/scene.h"
#include "settings/render_settings.h"

#include <vector>

namespace snell::app {

/// Options every rendering command accepts (method, spp, size, seed, light, oracle, ablations ...).
std::vector<OptionSpec> render_option_specs();

/// `--no-default-light`, for every command that loads a scene (info, render, view).
OptionSpec default_light_option();

/// The loader options the command line asks for: the default light unless --no-default-light.
LoadOptions parse_load_options(const Command& cmd);

/// Builds settings from parsed options; `scene` provides the default size (its camera's aspect) and is edited by
/// --light. Throws UsageError on impossible values and snell::Error on an invalid light position.
/// The settings the command line asks for. Both backends default to Sobol samples, both Fresnel branches at the
/// first boundary event and the `auto` volume estimator, which the CPU renderer resolves itself and the Vulkan
/// path through cpu::resolve_volume_estimator (docs/volume_estimator.md).
RenderSettings parse_render_settings(const Command& cmd, Scene& scene);

}  // namespace snell::app
