// Henyey–Greenstein with propagation directions (g > 0 forward): GLSL twin of renderer/core/phase.h.
#ifndef SNELL_PHASE_GLSL
#define SNELL_PHASE_GLSL

#include "lib/sampling.glsl"

float hg_phase(float cos_theta, float g) {
    float denom = 1.0 + g * g - 2.0 * g * cos_theta;
    return (1.0 - g * g) / (4.0 * SNELL_PI * denom * sqrt(denom));
}

float hg_sample_cos(float xi, float g) {
    if (abs(g) < 1e-3) return 1.0 - 2.0 * xi;
    float s = (1.0 - g * g) / (1.0 - g + 2.0 * g * xi);
    return clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
}

vec3 hg_sample(vec3 w_in, float g, float xi0, float xi1) {
    float cos_t = hg_sample_cos(xi0, g);
    float sin_t = sqrt(max(0.0, 1.0 - cos_t * cos_t));
    float phi = 2.0 * SNELL_PI * xi1;
    vec3 t, b;
    orthonormal_basis(w_in, t, b);
    return normalize(sin_t * cos(phi) * t + sin_t * sin(phi) * b + cos_t * w_in);
}

#endif
