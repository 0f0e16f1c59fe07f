# The `snell` executable: main.cpp over snell_app, the command-line front end as a library (the commands, the viewer
# — the only code that includes GLFW — and the benchmark), which the tests link instead of compiling its files again.
add_library(snell_app STATIC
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
    viewer/display_rows.cpp
    viewer/overlay_text.cpp
    viewer/script.cpp
    viewer/vulkan_window.cpp
    viewer/viewer_input.cpp
    viewer/script_player.cpp
    viewer/screen_images.cpp
    viewer/presenter.cpp
    viewer/overlay.cpp
    viewer/viewer.cpp
    bench/bench.cpp
    bench/plot_svg.cpp
    bench/error_curve.cpp
)
target_include_directories(snell_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(snell_app PUBLIC SNELL_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_link_libraries(snell_app PUBLIC snell::render snell::gpu snell::cpu snell::settings snell::solver snell::scene
                      snell::core snell::shaders snell::shader_layouts snell::glfw PkgConfig::IMGUI
                      PRIVATE snell::warnings)
add_library(snell::app ALIAS snell_app)
add_executable(snell main.cpp)
target_link_libraries(snell PRIVATE snell::app snell::warnings)

# The benchmark as build targets: `cmake --build build/release --target bench` runs `snell bench` with
# SNELL_BENCH_ARGS (default: the full run over the seven analogues, hours on 2 cores; see docs/benchmarks.md for
# the reduced settings that were measured), `--target bench-quick` the two-minute smoke run. Outputs go to
# BUILD/snell-bench and BUILD/snell-bench-quick.
set(SNELL_BENCH_ARGS "" CACHE STRING "extra arguments of the 'bench' target, e.g. --size 64x64 --curve-seconds 20")
separate_arguments(snell_bench_args UNIX_COMMAND "${SNELL_BENCH_ARGS}")
add_custom_target(bench
    COMMAND snell bench --out ${CMAKE_BINARY_DIR}/snell-bench ${snell_bench_args}
    DEPENDS snell
    USES_TERMINAL
    COMMENT "snell bench -> ${CMAKE_BINARY_DIR}/snell-bench")
add_custom_target(bench-quick
    COMMAND snell bench --quick --out ${CMAKE_BINARY_DIR}/snell-bench-quick
    DEPENDS snell
    USES_TERMINAL
    COMMENT "snell bench --quick -> ${CMAKE_BINARY_DIR}/snell-bench-quick")
