# snell::gpu — Vulkan compute: context, resources, pipelines and the progressive renderer (the only code that
# includes Vulkan, apart from the viewer's presentation in app/), and the scene BVH it traverses (bvh.cpp: Embree's
# builder, its only use outside cpu/).
add_library(snell_gpu STATIC
    vk_context.cpp
    vk_resources.cpp
    solver_data.cpp
    gpu_layouts.cpp
    gpu_scene.cpp
    gpu_renderer.cpp
    bvh.cpp
)
target_link_libraries(snell_gpu PUBLIC snell::settings snell::solver snell::scene snell::core snell::vulkan
                      PRIVATE snell::shaders snell::shader_layouts snell::embree snell::warnings)
add_library(snell::gpu ALIAS snell_gpu)
