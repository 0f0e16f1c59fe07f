// Optics of a smooth dielectric: GLSL twin of renderer/core/optics.h (same conventions: N outward, int_ior/ext_ior,
// w_v from P towards the receiver inside, w_l from P towards the light, eye directions propagate from the camera).
#ifndef SNELL_OPTICS_GLSL
#define SNELL_OPTICS_GLSL

/// Unpolarised Fresnel reflectance from index n_i to n_t; cos_t_out receives the transmitted cosine (0 under TIR).
float fresnel_dielectric(float cos_i, float n_i, float n_t, out float cos_t_out) {
    cos_i = clamp(cos_i, 0.0, 1.0);
    float ratio = n_i / n_t;
    float sin_t2 = ratio * ratio * max(0.0, 1.0 - cos_i * cos_i);
    if (sin_t2 >= 1.0) {
        cos_t_out = 0.0;
        return 1.0;
    }
    float cos_t = sqrt(1.0 - sin_t2);
    cos_t_out = cos_t;
    float rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    float rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

/// 1 − F_r at a refraction connection (method.md §9.2).
float fresnel_transmittance_connection(float cos_l, float cos_v, float eta) {
    float rs = (cos_l - eta * cos_v) / (cos_l + eta * cos_v);
    float rp = (eta * cos_l - cos_v) / (eta * cos_l + cos_v);
    return 1.0 - 0.5 * (rs * rs + rp * rp);
}

/// A thin pane's split of light arriving at ±cos_i to its normal (core/optics.h pane_split): x the mirrored F,
/// y the straight pass-through t·(1 − F), z the diffuse base (1 − t)(1 − F).
vec3 pane_split(float cos_i, float ior, float transmission) {
    float unused;
    float F = fresnel_dielectric(abs(cos_i), 1.0, ior, unused);
    return vec3(F, transmission * (1.0 - F), (1.0 - transmission) * (1.0 - F));
}

vec3 reflect_direction(vec3 d, vec3 n) { return d - 2.0 * dot(d, n) * n; }

vec3 refract_direction(vec3 d, vec3 n, float n_i, float n_t, float cos_t) {
    float ratio = n_i / n_t;
    float cos_i = -dot(d, n);
    return normalize(ratio * d + (ratio * cos_i - cos_t) * n);
}

#endif
