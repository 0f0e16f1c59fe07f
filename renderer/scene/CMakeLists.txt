# snell::scene — the flat Scene, glTF loading and validation, scene analysis.
add_library(snell_scene STATIC
    scene.cpp
    mesh_topology.cpp
    gltf_loader.cpp
    gltf_model.cpp
    gltf_accessors.cpp
    gltf_extensions.cpp
    gltf_materials.cpp
    gltf_meshes.cpp
    scene_validate.cpp
    scene_edit.cpp
    default_light.cpp
    volume_scatter.cpp
)
target_link_libraries(snell_scene PUBLIC snell::core PRIVATE snell::warnings snell::tinygltf snell::stb)
add_library(snell::scene ALIAS snell_scene)
