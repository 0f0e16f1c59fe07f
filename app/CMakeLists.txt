# The `snell` executable: command-line front end over the renderer libraries, the viewer (the only code that
# includes GLFW) and the benchmark.
add_executable(snell
    main.cpp
    cli.cpp
    cmd_info.cpp
    cmd_render.cpp
    cmd_diff.cpp
    cmd_view.cpp
    cmd_bench.cpp
    progress.cpp
    render_options.cpp
    render_output.cpp
    viewer/camera_control.cpp
    viewer/script.cpp
    viewer/vulkan_window.cpp
    viewer/viewer.cpp
    bench/bench.cpp
    bench/plot_svg.cpp
)
target_include_directories(snell PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(snell PRIVATE SNELL_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_link_libraries(snell PRIVATE snell::gpu snell::cpu snell::solver snell::scene snell::core snell::shaders
                      snell::shader_layouts snell::glfw PkgConfig::IMGUI snell::warnings)
