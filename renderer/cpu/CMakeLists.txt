# snell::cpu — the Embree CPU reference renderer (with gpu/bvh.cpp, which uses only Embree's BVH builder, the only code
# that includes <embree3/rtcore.h>).
add_library(snell_cpu STATIC
    embree_scene.cpp
    transport.cpp
    thin_pane.cpp
    light_paths.cpp
    cpu_renderer.cpp
    volume_choice.cpp
)
target_link_libraries(snell_cpu PUBLIC snell::settings snell::solver snell::scene snell::core PRIVATE snell::embree snell::warnings Threads::Threads)
add_library(snell::cpu ALIAS snell_cpu)
