# (A script, not a build: globbing seed files here is fine; sources are never globbed.)
# Runs one libFuzzer target for SECONDS over its corpus in the build tree, which is kept between runs so each
# run starts where the last left off; every run also adds the seeds: the committed corpus tests/fuzz/corpus/KIND/,
# the regressions and, for the glTF targets, the validator files and assets. DICT (optional) is a libFuzzer
# dictionary of the format's tokens.
file(GLOB stale "${WORK}/crash-*" "${WORK}/leak-*" "${WORK}/timeout-*" "${WORK}/oom-*" "${WORK}/slow-unit-*")
if(stale)
    file(REMOVE ${stale})
endif()
# A corpus that grew past 4000 inputs over many runs starts again from the seeds: each run first replays its
# whole corpus, and 4000 small inputs replay in a few seconds, a small part of SECONDS.
file(GLOB kept "${WORK}/corpus/*")
list(LENGTH kept n_kept)
if(n_kept GREATER 4000)
    file(REMOVE_RECURSE ${WORK}/corpus)
endif()
file(MAKE_DIRECTORY ${WORK}/corpus)
set(seeds)
if(KIND STREQUAL "glb")
    file(GLOB_RECURSE seeds "${SHARED}/assets-external/*.glb" "${SOURCE}/assets/*.glb" "${SOURCE}/tests/fuzz/regressions/*")
elseif(KIND STREQUAL "ascii")
    file(GLOB_RECURSE seeds "${SHARED}/assets-external/glTF-Validator-tests/*.gltf" "${SHARED}/assets-external/tinygltf-models/*.gltf"
                            "${SOURCE}/tests/fuzz/regressions/*")
endif()
file(GLOB committed "${SOURCE}/tests/fuzz/corpus/${KIND}/*")
list(APPEND seeds ${committed})
list(LENGTH seeds n)
if(n EQUAL 0)
    message(FATAL_ERROR "no fuzz seeds found for ${KIND} (under ${SHARED}/assets-external or tests/fuzz/corpus/${KIND})")
endif()
set(i 0)
foreach(s IN LISTS seeds)
    file(SIZE ${s} size)
    if(size LESS 200000)
        math(EXPR i "${i} + 1")
        configure_file(${s} ${WORK}/corpus/seed_${i} COPYONLY)
    endif()
endforeach()
set(dict_arg)
if(DICT)
    set(dict_arg -dict=${DICT})
endif()
message(STATUS "fuzzing ${FUZZER} for ${SECONDS} s from ${i} seeds and ${n_kept} inputs kept from earlier runs")
# -timeout: a hang is an input that takes 30 s. The slowest committed seed, assets/pool.glb, takes 3.5 s of CPU
# (5.3 s wall on an idle core) in the loader's closed-boundary check under ASan + coverage, and passed the former
# 10 s limit on a loaded 2-core machine while the other sanitizer tests ran beside it.
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=30 -rss_limit_mb=2048 -max_len=262144
                        -print_final_stats=1 ${dict_arg} -artifact_prefix=${WORK}/ ${WORK}/corpus
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fuzzer found a crash, leak or timeout (exit ${rc}); reproducer in ${WORK}/")
endif()
