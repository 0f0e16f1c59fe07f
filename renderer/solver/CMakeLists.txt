# snell::solver — the refraction-connection solver on the CPU, in double precision (method.md).
add_library(snell_solver STATIC
    boundary_mesh.cpp
    cull.cpp
    triangle_solve.cpp
    root_exclusion.cpp
    krawczyk.cpp
    effective_distance.cpp
    connect.cpp
    fused_cull_avx2.cpp
    root_curve.cpp
    curve_search.cpp
    scene_analysis.cpp
)
# shader_layouts: the host/device constants the CPU solver shares with its GLSL twin (root following's steps).
target_link_libraries(snell_solver PUBLIC snell::scene snell::core snell::shader_layouts PRIVATE snell::warnings)
add_library(snell::solver ALIAS snell_solver)
# sqrt and friends without errno: no library-call fallback beside every square root, and the lane loops vectorize.
target_compile_options(snell_solver PRIVATE -fno-math-errno)
