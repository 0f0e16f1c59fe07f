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

# snell_add_expected_failure(<name> <binary> <gtest filter> <regex> <label> <environment>): a negative control that
# passes only when the filtered tests fail with output matching the regex (support/expect_failure.cmake).
function(snell_add_expected_failure name binary filter expect label environment)
    add_test(NAME ${name}
        COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${binary}>;--gtest_filter=${filter};--gtest_also_run_disabled_tests"
                "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_failure.cmake)
    set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 300 ENVIRONMENT "${environment}")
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
        unit/thin_pane_loader_test.cpp
        unit/assets_test.cpp
        unit/pn_tree_test.cpp
        unit/error_curve_test.cpp
        unit/viewer_script_test.cpp
        unit/viewer_display_test.cpp
        unit/default_light_test.cpp
        unit/volume_scatter_test.cpp
        unit/render_settings_test.cpp
    LIBS snell::app snell::solver snell::scene snell::core)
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
        solver/curve_search_test.cpp
        solver/recall_truth_test.cpp
        solver/recall_holdout_test.cpp
        solver/root_exclusion_test.cpp
        solver/fused_cull_test.cpp
        solver/directional_light_test.cpp
    LIBS snell::solver)

snell_add_test(snell_render_tests LABEL render TIMEOUT 1500
    SOURCES
        render/analytic_radiance_test.cpp
        render/reference_comparison_test.cpp
        render/determinism_test.cpp
        render/volume_estimator_test.cpp
        render/volume_choice_test.cpp
        render/variance_calibration_test.cpp
        render/small_render_test.cpp
        render/sanitizer_controls_test.cpp
        render/light_kinds_test.cpp
        render/thin_pane_test.cpp
    LIBS snell::cpu)

snell_add_test(snell_app_tests LABEL app TIMEOUT 600
    SOURCES
        app/cli_test.cpp
        app/viewer_test.cpp
    LIBS snell::core)
add_dependencies(snell_app_tests snell)

# Every Vulkan test binary compiles support/validation_check.cpp: after its last test and the destruction of every
# context it made, any validation-layer message not produced on purpose by a negative control fails the run.
snell_add_test(snell_parity_tests LABEL parity TIMEOUT 900
    SOURCES
        parity/parity_harness.cpp
        parity/layout_probe_test.cpp
        parity/solver_parity_test.cpp
        parity/optics_rng_parity_test.cpp
        parity/connect_parity_test.cpp
        parity/bvh_parity_test.cpp
        parity/validation_test.cpp
        support/validation_check.cpp
    LIBS snell::gpu snell::cpu snell::shaders snell::shader_layouts)

snell_add_test(snell_gpu_render_tests LABEL render TIMEOUT 1500
    SOURCES
        render/gpu_render_test.cpp
        render/gpu_sampler_test.cpp
        render/gpu_integrate_test.cpp
        render/gpu_timeout_test.cpp
        render/gpu_light_kinds_test.cpp
        render/gpu_thin_pane_test.cpp
        render/gpu_baseline_test.cpp
        render/renderer_interface_test.cpp
        support/validation_check.cpp
    LIBS snell::render snell::gpu snell::cpu)
# The stored baselines of render/gpu_baseline_test.cpp (tests/baselines/<backend class>/), rendered at high sample
# counts on this machine's Vulkan device; only this target writes them.
add_custom_target(regenerate-baselines
    COMMAND ${CMAKE_COMMAND} -E env SNELL_REGENERATE_BASELINES=1 $<TARGET_FILE:snell_gpu_render_tests> --gtest_filter=StoredBaselines/*
    DEPENDS snell_gpu_render_tests USES_TERMINAL)
# The Vulkan tests once more under VK_LAYER_KHRONOS_validation: each binary fails on any validation message, those
# emitted when its devices and instances are destroyed included (support/validation_check.cpp).
# Under the asan preset LeakSanitizer reports 128 bytes per compute pipeline realloc'ed from lavapipe's JIT-compiled
# shader code (frames in an "<unknown module>" at each pipeline's code address, so no suppression file can name
# it); leak detection is off for these runs, ASan's memory-error checks stay on. Our own Vulkan objects are
# checked by the validation layer (object tracking at vkDestroyDevice and vkDestroyInstance) and the viewer's
# bounded-memory test.
set(validation_asan "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
add_test(NAME gpu_render_tests_under_validation
    COMMAND snell_gpu_render_tests --gtest_filter=GpuRenderer.*:EveryCommittedScene/GpuVsCpu.AgreesStatistically/cuboctahedron*:EveryCommittedScene/GpuVsCpu.AgreesStatistically/glass_tile
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Every parity test (one process, ~15 s on lavapipe: the layer costs little on few, large dispatches).
add_test(NAME parity_tests_under_validation COMMAND snell_parity_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Synchronisation validation once (VkValidationFeaturesEXT, which Debian 12's layer 1.3.239 supports): the renderer's
# accumulation, restart and method-switch paths and one committed scene. The viewer's resize and minimise path runs
# under it too (app/viewer_test.cpp).
add_test(NAME gpu_render_tests_under_sync_validation
    COMMAND snell_gpu_render_tests --gtest_filter=GpuRenderer.*:EveryCommittedScene/GpuVsCpu.AgreesStatistically/glass_tile
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(gpu_render_tests_under_validation parity_tests_under_validation PROPERTIES LABELS robustness
    TIMEOUT 1200 ENVIRONMENT "SNELL_VK_VALIDATION=1;${validation_asan}")
set_tests_properties(gpu_render_tests_under_sync_validation PROPERTIES LABELS robustness TIMEOUT 1200
    ENVIRONMENT "SNELL_VK_VALIDATION=sync;${validation_asan}")
# Negative controls of the binaries' final check: with SNELL_VK_TEST_LEAK=1 every context leaks one fence, which the
# layer reports only inside vkDestroyDevice, after every test body has passed; each binary must then fail, naming it.
snell_add_expected_failure(snell_gpu_render_tests_fail_on_a_leak_at_device_destruction snell_gpu_render_tests
    GpuRenderer.AccumulationRestartsAndIsDeterministic "VkFence[^\n]*has not been destroyed" robustness
    "SNELL_VK_VALIDATION=1;SNELL_VK_TEST_LEAK=1;${validation_asan}")
snell_add_expected_failure(snell_parity_tests_fail_on_a_leak_at_device_destruction snell_parity_tests
    LayoutProbe.* "VkFence[^\n]*has not been destroyed" robustness "SNELL_VK_VALIDATION=1;SNELL_VK_TEST_LEAK=1;${validation_asan}")

# --- Sanitizers over the layers that matter (issue 12 item 6) ----------------------------------------------------
# The asan preset (tests/ci.sh) runs the unit and robustness labels in full, which include the parity binary and
# the GPU renderer tests under validation above, and these reduced runs of the solver and render layers (label
# sanitize): each binary once, in one process, without its largest random sets and brute-force truths.
if(SNELL_SANITIZE)
    # Every solver module (flat Newton, shading Gauss-Newton, Krawczyk, tree and culling with its conservativeness
    # property, effective distance, root curves, the exhaustive truth) runs here; left out are the six tests that
    # take 133 s of the layer's 161 s in the release run (random sets of thousands of configurations, the brute-force
    # root curves, the big-eta hard cases): the same code on more inputs. Also left out: HeldOutRecallHardCases
    # (recall_holdout_test.cpp), whose generators are not yet sequenced for clang's left-to-right argument order,
    # so clang draws another set than the GCC one its floors were measured on (3 misses against 2, 79 pairs against
    # 80 in the asan build); the release run checks it.
    add_test(NAME solver_tests_reduced
        COMMAND snell_solver_tests "--gtest_filter=-RootCurve.IntegratingEstimatorMatchesBruteForceThroughFolds:ShadingSolver.HeuristicOracleRecallOnRandomConfigurations:HeldOutRecall.*:HeldOutRecallHardCases.*:HardCases.LargeEtaDiamond:HardCases.EtaBelowOneBubble:ExhaustiveTruth.GuaranteedOracleFindsBothRootsOfConstructedNearFoldPairs")
    # The CPU renderer on every committed scene at 12x10 pixels with the command line's defaults, its thread
    # determinism, the variance calibration and the analytic index-matched box (the statistical scene comparisons
    # need thousands of samples and stay in the release run).
    add_test(NAME render_tests_reduced
        COMMAND snell_render_tests "--gtest_filter=EveryCommittedScene/SmallRender.*:Determinism.*:VarianceCalibration.*:AnalyticRadiance.IndexMatchedBoxEqualsQuadratureOfSingleScattering")
    # `snell diff` on truncated, empty, absurd-dimension and corrupt EXR/PFM/PNG files (exit 2, one line naming the
    # file) with the ASan-built snell: issue 12's done-when asks for it under ASan, and the app label is not run here.
    add_test(NAME diff_refuses_malformed_images_under_asan
        COMMAND snell_app_tests "--gtest_filter=Cli.DiffRefusesMalformedImagesWithOneLineAndExitTwo")
    set_tests_properties(solver_tests_reduced render_tests_reduced diff_refuses_malformed_images_under_asan
        PROPERTIES LABELS sanitize TIMEOUT 900)
    # Negative controls (render/sanitizer_controls_test.cpp): a heap overflow and a signed overflow in a test
    # binary of these runs must stop it with the sanitizer's report under the preset's options.
    snell_add_expected_failure(asan_stops_a_heap_overflow snell_render_tests
        SanitizerControl.DISABLED_HeapBufferOverflowStopsAsan "AddressSanitizer: heap-buffer-overflow" sanitize "")
    snell_add_expected_failure(ubsan_stops_a_signed_overflow snell_render_tests
        SanitizerControl.DISABLED_SignedOverflowStopsUbsan "runtime error: signed integer overflow" sanitize "")
endif()
# The tsan preset builds only snell_render_tests and runs this (label tsan): the multi-threaded CPU renderer on every
# committed scene, one thread against three, and cancellation from the progress callback.
if(SNELL_TSAN)
    add_test(NAME render_tests_under_tsan
        COMMAND snell_render_tests "--gtest_filter=EveryCommittedScene/SmallRender.*:Determinism.*")
    set(tsan_options "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/tsan.supp")
    set_tests_properties(render_tests_under_tsan PROPERTIES LABELS tsan TIMEOUT 900 ENVIRONMENT "${tsan_options}")
    # Negative control: two threads tracing into one RenderStats race in our transport code, with the suppressions
    # in force; TSan must stop the run naming that code.
    snell_add_expected_failure(tsan_stops_a_race_in_our_transport_code snell_render_tests
        SanitizerControl.DISABLED_TwoThreadsSharingOneRenderStatsStopTsan
        "ThreadSanitizer: data race.*renderer/cpu/transport" tsan "${tsan_options}")
endif()

# --- Code size (issue 13 item 3): label style ---------------------------------------------------------------------
# No C++ source file under app/, renderer/ or tests/ over 600 lines and no function over 120 (declaration to closing
# brace). Debian 12 packages no lizard, so style/check_code_size.py counts function bodies by braces, for this
# tree's style; its self-test shows that it catches a 121-line function and a 601-line file and is not fooled by
# braces in comments, literals, raw strings, initializers or lambdas.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME code_size
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/style/check_code_size.py ${PROJECT_SOURCE_DIR} app renderer tests)
add_test(NAME code_size_checker_self_test
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/style/check_code_size.py --self-test)
set_tests_properties(code_size code_size_checker_self_test PROPERTIES LABELS style TIMEOUT 60)

add_subdirectory(fuzz)

# Solver timing and root-set comparison between builds (tests/bench/solver_bench.cpp); not a test.
add_executable(snell_solver_bench bench/solver_bench.cpp)
target_link_libraries(snell_solver_bench PRIVATE snell::solver snell::scene snell::core snell::warnings)
target_include_directories(snell_solver_bench PRIVATE ${PROJECT_SOURCE_DIR}/renderer)
