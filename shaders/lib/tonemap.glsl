// Display tone mappers: GLSL twin of tone_map() and srgb_encode() in renderer/core/image.cpp.
#ifndef SNELL_TONEMAP_GLSL
#define SNELL_TONEMAP_GLSL

// The mapper ids SNELL_TONEMAP_* are shared/layouts.h's (snell::ToneMapper's values).

vec3 tone_map(vec3 linear_rgb, uint mapper, float exposure_stops) {
    vec3 c = max(linear_rgb * exp2(exposure_stops), vec3(0.0));
    if (mapper == SNELL_TONEMAP_LINEAR) return min(c, vec3(1.0));
    if (mapper == SNELL_TONEMAP_ACES) {
        // Narkowicz 2015 fit of the ACES filmic curve.
        return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
    }
    // Khronos PBR Neutral.
    const float start_compression = 0.8 - 0.04, desaturation = 0.15;
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < start_compression) return clamp(c, 0.0, 1.0);
    const float d = 1.0 - start_compression;
    float new_peak = 1.0 - d * d / (peak + d - start_compression);
    c *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return clamp(mix(c, vec3(new_peak), g), 0.0, 1.0);
}

float srgb_encode(float l) {
    l = clamp(l, 0.0, 1.0);
    return l <= 0.0031308 ? 12.92 * l : 1.055 * pow(l, 1.0 / 2.4) - 0.055;
}

#endif
