# snell::render — one interface above the two renderers (render/renderer.h): the command line and the benchmark
# make a renderer for a backend through it and get the same settings check, result, progress and cancellation.
add_library(snell_render STATIC
    renderer.cpp
)
target_link_libraries(snell_render PUBLIC snell::cpu snell::gpu snell::settings snell::scene snell::core
                      PRIVATE snell::warnings)
add_library(snell::render ALIAS snell_render)
