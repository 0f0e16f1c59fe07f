// Fresnel and refraction: closed-form values, symmetry, TIR, and Snell's law on random directions.
#include "core/optics.h"
#include "core/rng.h"
#include "core/sampling.h"

#include <gtest/gtest.h>

namespace snell {

TEST(Optics, NormalIncidenceReflectance) {
    double cos_t = 0;
    for (double eta : {1.33, 1.5, 2.42}) {
        double expected = ((eta - 1) / (eta + 1)) * ((eta - 1) / (eta + 1));
        EXPECT_NEAR(fresnel_dielectric(1.0, 1.0, eta, cos_t), expected, 1e-15);
        EXPECT_NEAR(fresnel_dielectric(1.0, eta, 1.0, cos_t), expected, 1e-15);  // same from inside
        EXPECT_NEAR(cos_t, 1.0, 1e-15);
    }
}

TEST(Optics, TotalInternalReflectionBeyondCriticalAngle) {
    double eta = 1.5, cos_t = -1;
    double critical = std::asin(1.0 / eta);
    EXPECT_EQ(fresnel_dielectric(std::cos(critical + 1e-3), eta, 1.0, cos_t), 1.0);
    EXPECT_EQ(cos_t, 0.0);
    EXPECT_LT(fresnel_dielectric(std::cos(critical - 1e-3), eta, 1.0, cos_t), 1.0);
}

TEST(Optics, ReflectanceIsSymmetricInDirection) {
    // F(θ_L outside → θ_V inside) equals F(θ_V inside → θ_L outside): reciprocity of the smooth dielectric.
    for (double theta_l = 0.0; theta_l < 1.5; theta_l += 0.05) {
        double eta = 1.5, cos_v = 0;
        double f_in = fresnel_dielectric(std::cos(theta_l), 1.0, eta, cos_v);
        double cos_l = 0;
        double f_out = fresnel_dielectric(cos_v, eta, 1.0, cos_l);
        EXPECT_NEAR(f_in, f_out, 1e-14);
        EXPECT_NEAR(cos_l, std::cos(theta_l), 1e-12);
        // The connection form of method.md §9.2 agrees.
        EXPECT_NEAR(1.0 - fresnel_transmittance_connection(std::cos(theta_l), cos_v, eta), f_in, 1e-14);
    }
}

TEST(Optics, RefractionObeysSnellsLaw) {
    Rng rng(1, 2, 3);
    for (int i = 0; i < 1000; ++i) {
        glm::dvec3 n(0, 0, 1);
        double u2 = rng.next_double(), u1 = rng.next_double();  // GCC's argument order, made explicit for clang
        glm::dvec3 d = sample_uniform_sphere(u1, u2);
        if (d.z >= -1e-3) d.z = -d.z - 1e-3;
        d = glm::normalize(d);
        double n1 = 1.0, n2 = 1.33, cos_t = 0;
        double f = fresnel_dielectric(-d.z, n1, n2, cos_t);
        ASSERT_LT(f, 1.0);
        glm::dvec3 t = refract_direction(d, n, n1, n2, cos_t);
        double sin_i = std::sqrt(1 - d.z * d.z), sin_t = std::sqrt(1 - t.z * t.z);
        EXPECT_NEAR(n1 * sin_i, n2 * sin_t, 1e-12);
        EXPECT_NEAR(-t.z, cos_t, 1e-12);
        // Tangential directions agree (coplanar, same side).
        glm::dvec2 ti(d.x, d.y), tt(t.x, t.y);
        if (glm::length(ti) > 1e-6) {
            EXPECT_GT(glm::dot(ti, tt), 0.0);
        }
        glm::dvec3 r = reflect_direction(d, n);
        EXPECT_NEAR(r.z, -d.z, 1e-15);
    }
}

}  // namespace snell
