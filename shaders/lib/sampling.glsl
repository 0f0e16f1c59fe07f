// Warps with their pdfs and an orthonormal basis: GLSL twin of renderer/core/sampling.h and core/math.h.
#ifndef SNELL_SAMPLING_GLSL
#define SNELL_SAMPLING_GLSL

const float SNELL_PI = 3.14159265358979323846;

/// Duff et al. 2017 orthonormal basis around the unit n.
void orthonormal_basis(vec3 n, out vec3 t, out vec3 b) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float bb = n.x * n.y * a;
    t = vec3(1.0 + s * n.x * n.x * a, s * bb, -s * n.x);
    b = vec3(bb, s + n.y * n.y * a, -n.y);
}

vec3 sample_uniform_cap(vec3 axis, float cos_max, float u0, float u1) {
    float z = 1.0 - u0 * (1.0 - cos_max);
    float r = sqrt(max(0.0, 1.0 - z * z));
    float phi = 2.0 * SNELL_PI * u1;
    vec3 t, b;
    orthonormal_basis(axis, t, b);
    return normalize(r * cos(phi) * t + r * sin(phi) * b + z * axis);
}

vec3 sample_cosine_hemisphere(vec3 n, float u0, float u1) {
    float r = sqrt(u0);
    float phi = 2.0 * SNELL_PI * u1;
    float z = sqrt(max(0.0, 1.0 - u0));
    vec3 t, b;
    orthonormal_basis(n, t, b);
    return normalize(r * cos(phi) * t + r * sin(phi) * b + z * n);
}

#endif
