# libFuzzer targets over the glTF loader (ASCII and GLB entry points), built only by the asan preset (clang).
# ctest runs each for a bounded time, seeded with the glTF-Validator test files and the committed assets.
if(NOT SNELL_FUZZ)
    return()
endif()

foreach(entry ascii glb)
    add_executable(fuzz_gltf_${entry} fuzz_gltf_loader.cpp)
    target_compile_definitions(fuzz_gltf_${entry} PRIVATE SNELL_FUZZ_BINARY=$<STREQUAL:${entry},glb>)
    target_compile_options(fuzz_gltf_${entry} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_gltf_${entry} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_gltf_${entry} PRIVATE snell::scene snell::core snell::warnings)
endforeach()

set(SNELL_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs under ctest")
set(seed_glb "${CMAKE_CURRENT_BINARY_DIR}/seeds_glb")
set(seed_ascii "${CMAKE_CURRENT_BINARY_DIR}/seeds_ascii")
add_test(NAME fuzz_gltf_ascii
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_gltf_ascii> -DKIND=ascii -DSECONDS=${SNELL_FUZZ_SECONDS}
            -DSHARED=${SNELL_SHARED_DIR} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${seed_ascii}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
add_test(NAME fuzz_gltf_glb
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_gltf_glb> -DKIND=glb -DSECONDS=${SNELL_FUZZ_SECONDS}
            -DSHARED=${SNELL_SHARED_DIR} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${seed_glb}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz_gltf_ascii fuzz_gltf_glb PROPERTIES LABELS robustness TIMEOUT 600)
