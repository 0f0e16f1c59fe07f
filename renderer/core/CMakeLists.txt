# snell::core — GLM-only math and data: optics, phase, sampling, rng, image, camera.
add_library(snell_core STATIC
    image.cpp
    image_compare.cpp
)
target_include_directories(snell_core PUBLIC ${PROJECT_SOURCE_DIR}/renderer)
target_link_libraries(snell_core PUBLIC snell::glm PRIVATE snell::warnings snell::stb snell::tinyexr)
add_library(snell::core ALIAS snell_core)
