// libFuzzer entry over the image readers `snell diff` and the viewer's tests use: any bytes must decode to a
// well-formed image within the limits or throw snell::Error on one line naming the file, never crash, hang,
// leak or allocate for a header's claim. Built three times: SNELL_FUZZ_FORMAT 0 = EXR, 1 = PFM, 2 = PNG.
#include "core/error.h"
#include "core/image.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const snell::ImageFormat k_formats[3] = {snell::ImageFormat::exr, snell::ImageFormat::pfm,
                                                    snell::ImageFormat::png};
    // Smaller than the command line's limits so every decode stays within libFuzzer's 2 GiB RSS limit:
    // 2^20 pixels are 12 MiB as float RGB and 16 MiB per tinyexr plane set of 4.
    snell::ImageReadLimits limits;
    limits.max_side = 4096;
    limits.max_pixels = size_t(1) << 20;
    limits.max_file_bytes = size_t(1) << 22;
    const std::string name = "fuzz-input";
    try {
        snell::Image image = snell::read_image_from_memory(data, size, k_formats[SNELL_FUZZ_FORMAT], name, limits);
        const bool well_formed = image.width >= 1 && image.height >= 1 && image.width <= limits.max_side &&
                                 image.height <= limits.max_side && image.pixel_count() <= limits.max_pixels &&
                                 image.rgb.size() == 3 * image.pixel_count();
        if (!well_formed) __builtin_trap();
    } catch (const snell::Error& e) {
        // The command line's promise: one line, naming the file.
        const std::string what = e.what();
        if (what.compare(0, name.size(), name) != 0 || what.find('\n') != std::string::npos) __builtin_trap();
    }
    return 0;
}
