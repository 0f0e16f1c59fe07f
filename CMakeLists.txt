# snell: single scattering in refractive media with triangle-mesh boundaries (Walter et al. 2009).
cmake_minimum_required(VERSION 3.25)
project(snell VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SNELL_WERROR "Treat warnings as errors" OFF)
option(SNELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SNELL_TSAN "Build with ThreadSanitizer (the tsan preset: only the CPU renderer's tests are built and run)" OFF)
option(SNELL_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SNELL_BUILD_TESTS "Build the test suite" ON)

# --- warnings: one INTERFACE target every snell target links -------------------------------------------------
add_library(snell_warnings INTERFACE)
target_compile_options(snell_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                -Wcast-align -Wunused -Woverloaded-virtual
                                                -Wformat=2 -Wimplicit-fallthrough
                                                # Vulkan structs are initialised as {VK_STRUCTURE_TYPE_...} with the
                                                # other members zero by design.
                                                -Wno-missing-field-initializers)
if(SNELL_WERROR)
    target_compile_options(snell_warnings INTERFACE -Werror)
endif()
add_library(snell::warnings ALIAS snell_warnings)

# --- sanitizers: applied globally so third-party glue (tinygltf's TU) is instrumented too --------------------
if(SNELL_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()
if(SNELL_TSAN)
    if(SNELL_SANITIZE)
        message(FATAL_ERROR "SNELL_TSAN and SNELL_SANITIZE cannot be combined (ThreadSanitizer excludes ASan)")
    endif()
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
    add_link_options(-fsanitize=thread)
endif()
if(SNELL_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SNELL_FUZZ needs clang (libFuzzer); use the asan preset")
endif()
if(SNELL_FUZZ)
    # Coverage counters in every translation unit (the loader, tinygltf's, stb's), not only the fuzz entry: without
    # them libFuzzer sees 77 edges and mutates blindly. Linking libFuzzer's main stays with the fuzz targets.
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)

add_subdirectory(third_party)
add_subdirectory(shaders)
add_subdirectory(renderer)
add_subdirectory(app)

if(SNELL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
