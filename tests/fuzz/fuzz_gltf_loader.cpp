// libFuzzer entry over the glTF loader: any input must load or throw snell::Error, never crash, hang or leak.
// Built twice: SNELL_FUZZ_BINARY=1 feeds the GLB parser, 0 the JSON parser. No base folder: every external URI
// must be refused without touching the file system.
#include "core/error.h"
#include "scene/gltf_loader.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    snell::LoadLimits limits;
    limits.max_file_bytes = size_t(1) << 22;
    limits.max_image_pixels = size_t(1) << 20;
    limits.max_triangles = size_t(1) << 18;
    try {
        snell::Scene s = snell::load_scene_from_memory(data, size, "fuzz-input", SNELL_FUZZ_BINARY != 0, "", limits);
        (void)s;
    } catch (const snell::Error&) {
    }
    return 0;
}
