# Test suite: one gtest binary per layer, labelled per ../shared/docs/testing.md
# (unit, solver, parity, render, app, robustness). `ctest -L unit` runs only the cheapest layer.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

set(SNELL_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The project's shared folder (docs, assets-external, peer-reference)")
if(NOT EXISTS "${SNELL_SHARED_DIR}/assets-external" OR NOT EXISTS "${SNELL_SHARED_DIR}/peer-reference")
    # The external-file and peer-reference tests fail (not skip) without it: say why at configure time.
    message(WARNING "SNELL_SHARED_DIR=${SNELL_SHARED_DIR} has no assets-external/ or peer-reference/: the ExternalFiles "
                    "and PeerReference tests will fail. Clone next to the shared folder or pass -DSNELL_SHARED_DIR=...")
endif()

add_library(snell_test_support STATIC support/gltf_writer.cpp support/solver_fixtures.cpp support/render_compare.cpp)
target_include_directories(snell_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(snell_test_support PUBLIC snell::solver snell::warnings)
target_compile_definitions(snell_test_support PUBLIC
    SNELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SNELL_SHARED_DIR="${SNELL_SHARED_DIR}"
    SNELL_EXECUTABLE="$<TARGET_FILE:snell>")

# snell_add_test(<name> LABEL <label> SOURCES ... LIBS ...)
function(snell_add_test name)
    cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE snell_test_support ${ARG_LIBS} GTest::gtest GTest::gtest_main snell::warnings)
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 600)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

snell_add_test(snell_unit_tests LABEL unit
    SOURCES
        unit/optics_test.cpp
        unit/phase_test.cpp
        unit/rng_test.cpp
        unit/image_test.cpp
        unit/image_compare_test.cpp
        unit/mesh_topology_test.cpp
        unit/loader_test.cpp
        unit/assets_test.cpp
        unit/pn_tree_test.cpp
        unit/error_curve_test.cpp
        unit/viewer_script_test.cpp
        ${PROJECT_SOURCE_DIR}/app/bench/error_curve.cpp
        ${PROJECT_SOURCE_DIR}/app/viewer/script.cpp
    LIBS snell::solver snell::scene snell::core)
add_dependencies(snell_unit_tests snell)

snell_add_test(snell_robustness_tests LABEL robustness
    SOURCES
        robustness/external_files_test.cpp
        robustness/sandbox_test.cpp
    LIBS snell::scene snell::core nlohmann_json::nlohmann_json)

snell_add_test(snell_solver_tests LABEL solver TIMEOUT 1200
    SOURCES
        solver/flat_solver_test.cpp
        solver/shading_solver_test.cpp
        solver/hard_cases_test.cpp
        solver/hard_cases_geometry_test.cpp
        solver/effective_distance_test.cpp
        solver/mesh_query_test.cpp
        solver/root_curve_test.cpp
        solver/recall_truth_test.cpp
        solver/recall_holdout_test.cpp
        solver/root_exclusion_test.cpp
        solver/fused_cull_test.cpp
    LIBS snell::solver)

snell_add_test(snell_render_tests LABEL render TIMEOUT 1500
    SOURCES
        render/analytic_radiance_test.cpp
        render/reference_comparison_test.cpp
        render/determinism_test.cpp
        render/volume_estimator_test.cpp
        render/variance_calibration_test.cpp
    LIBS snell::cpu)

snell_add_test(snell_app_tests LABEL app TIMEOUT 600
    SOURCES
        app/cli_test.cpp
        app/viewer_test.cpp
    LIBS snell::core)
add_dependencies(snell_app_tests snell)

snell_add_test(snell_parity_tests LABEL parity TIMEOUT 900
    SOURCES
        parity/parity_harness.cpp
        parity/layout_probe_test.cpp
        parity/solver_parity_test.cpp
        parity/connect_parity_test.cpp
    LIBS snell::gpu snell::shaders snell::shader_layouts)

snell_add_test(snell_gpu_render_tests LABEL render TIMEOUT 1500
    SOURCES
        render/gpu_render_test.cpp
        render/gpu_sampler_test.cpp
    LIBS snell::gpu snell::cpu)
# The Vulkan tests once more under VK_LAYER_KHRONOS_validation: every test fails on any validation message.
add_test(NAME gpu_render_tests_under_validation
    COMMAND snell_gpu_render_tests --gtest_filter=GpuRenderer.*:EveryCommittedScene/GpuVsCpu.AgreesStatistically/cuboctahedron*:EveryCommittedScene/GpuVsCpu.AgreesStatistically/glass_tile
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Under the asan preset LeakSanitizer reports 128 bytes per compute pipeline realloc'ed from lavapipe's JIT-compiled
# shader code (frames in an "<unknown module>" at each pipeline's code address, so no suppression file can name
# it); leak detection is off for this one test, ASan's memory-error checks stay on. Our own Vulkan objects are
# checked by the validation layer (object tracking at vkDestroyDevice) and the viewer's bounded-memory test.
set_tests_properties(gpu_render_tests_under_validation PROPERTIES LABELS robustness TIMEOUT 1200
    ENVIRONMENT "SNELL_VK_VALIDATION=1;ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

add_subdirectory(fuzz)

# Solver timing and root-set comparison between builds (tests/bench/solver_bench.cpp); not a test.
add_executable(snell_solver_bench bench/solver_bench.cpp)
target_link_libraries(snell_solver_bench PRIVATE snell::solver snell::scene snell::core snell::warnings)
target_include_directories(snell_solver_bench PRIVATE ${PROJECT_SOURCE_DIR}/renderer)
