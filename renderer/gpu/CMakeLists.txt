# snell::gpu — Vulkan compute: context, resources, pipelines and the progressive renderer (the only code that
# includes Vulkan, apart from the viewer's presentation in app/).
add_library(snell_gpu STATIC
    vk_context.cpp
    vk_resources.cpp
    solver_data.cpp
    gpu_layouts.cpp
    gpu_scene.cpp
    gpu_renderer.cpp
)
target_link_libraries(snell_gpu PUBLIC snell::solver snell::scene snell::core snell::vulkan
                      PRIVATE snell::shaders snell::shader_layouts snell::warnings)
add_library(snell::gpu ALIAS snell_gpu)
