# libFuzzer targets over every reader of user files, built only by the asan preset (clang): the glTF loader
# (ASCII and GLB entry points), the EXR, PFM and PNG readers (`snell diff`), the viewer's script parser and the
# command-line parser. ctest runs each for a bounded time (label robustness) over a corpus kept in the build
# tree between runs, seeded from tests/fuzz/corpus/ and, for glTF, the validator files and assets.
if(NOT SNELL_FUZZ)
    return()
endif()

function(snell_add_fuzzer name)
    add_executable(${name} ${ARGN})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

foreach(entry ascii glb)
    snell_add_fuzzer(fuzz_gltf_${entry} fuzz_gltf_loader.cpp)
    target_compile_definitions(fuzz_gltf_${entry} PRIVATE SNELL_FUZZ_BINARY=$<STREQUAL:${entry},glb>)
    target_link_libraries(fuzz_gltf_${entry} PRIVATE snell::scene snell::core snell::warnings)
endforeach()
set(format_index_exr 0)
set(format_index_pfm 1)
set(format_index_png 2)
foreach(format exr pfm png)
    snell_add_fuzzer(fuzz_image_${format} fuzz_image_reader.cpp)
    target_compile_definitions(fuzz_image_${format} PRIVATE SNELL_FUZZ_FORMAT=${format_index_${format}})
    target_link_libraries(fuzz_image_${format} PRIVATE snell::core snell::warnings)
endforeach()
snell_add_fuzzer(fuzz_viewer_script fuzz_viewer_script.cpp ${PROJECT_SOURCE_DIR}/app/viewer/script.cpp)
target_link_libraries(fuzz_viewer_script PRIVATE snell::core snell::warnings)
snell_add_fuzzer(fuzz_cli fuzz_cli.cpp ${PROJECT_SOURCE_DIR}/app/cli.cpp)
target_link_libraries(fuzz_cli PRIVATE snell::warnings)

set(SNELL_FUZZ_SECONDS 60 CACHE STRING "Seconds each glTF fuzz target runs under ctest (the others a third of it)")
# The five newer targets run a third of the knob each (20 s at the default): their inputs are small and their
# code shallow next to the loader's, and it keeps the added CI time to 100 s of fuzzing (50 s on 2 cores).
math(EXPR short_seconds "(${SNELL_FUZZ_SECONDS} + 2) / 3")
# fuzz_add_run(<test name> <target> <corpus kind> <seconds> [dictionary])
function(fuzz_add_run test target kind seconds)
    set(dict "")
    if(ARGC GREATER 4)
        set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${ARGV4})
    endif()
    add_test(NAME ${test}
        COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${target}> -DKIND=${kind} -DSECONDS=${seconds}
                -DSHARED=${SNELL_SHARED_DIR} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work_${kind}
                -DDICT=${dict} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    set_tests_properties(${test} PROPERTIES LABELS robustness TIMEOUT 600)
endfunction()
fuzz_add_run(fuzz_gltf_ascii fuzz_gltf_ascii ascii ${SNELL_FUZZ_SECONDS} dict/gltf.dict)
fuzz_add_run(fuzz_gltf_glb fuzz_gltf_glb glb ${SNELL_FUZZ_SECONDS} dict/gltf.dict)
fuzz_add_run(fuzz_image_exr fuzz_image_exr exr ${short_seconds} dict/exr.dict)
fuzz_add_run(fuzz_image_pfm fuzz_image_pfm pfm ${short_seconds} dict/pfm.dict)
fuzz_add_run(fuzz_image_png fuzz_image_png png ${short_seconds} dict/png.dict)
fuzz_add_run(fuzz_viewer_script fuzz_viewer_script script ${short_seconds} dict/script.dict)
fuzz_add_run(fuzz_cli fuzz_cli cli ${short_seconds} dict/cli.dict)
