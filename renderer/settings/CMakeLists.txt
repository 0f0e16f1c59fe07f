# snell::settings — what to render and how (RenderSettings), what a render returns (RenderResult), and the one
# check of settings against a scene and backend that both renderers and the command line use.
add_library(snell_settings STATIC
    render_settings.cpp
)
target_link_libraries(snell_settings PUBLIC snell::solver snell::scene snell::core PRIVATE snell::warnings)
add_library(snell::settings ALIAS snell_settings)
