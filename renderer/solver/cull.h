// Conservative culling tests for tree nodes and triangles (method.md §6): sidedness, critical-angle cone, spindle
// and half-vector cone; and a spot light's outer cone. Each returns true when NO valid refraction path V–P–L can have
// P inside the bounded set (the spot cone's: none that carries light), and every threshold carries the slack ε_ang so
// rounding never culls a real root.
#pragma once

#include "solver/boundary_mesh.h"

#include <glm/glm.hpp>

namespace snell::solver {

/// Per-query constants shared by every test: V, L, η and the derived limits of method.md §1.4.
struct CullFrame {
    glm::dvec3 v{0.0};
    glm::dvec3 l{0.0};           ///< the light point L, or the unit ω_L towards a light at infinity
    bool l_at_infinity = false;  ///< directional light: θ_L = 0 from every set, the spindle is a cone from V (below)
    double eta = 1.5;
    double sigma = 1.0;        ///< sgn(η − 1)
    double kappa = 1.0 / 1.5;  ///< min(η, 1/η) = cos δ_max
    double theta_v_max = 0;    ///< asin(min(1, 1/η))
    double theta_l_max = 0;    ///< asin(min(1, η))
    double delta_max = 0;      ///< acos κ
    double rho_max = 0;        ///< spindle's largest radius (ℓ/2)·tan(δ_max/2)
    double spindle_r = 0;      ///< R = ℓ/(2 sin δ_max)
    double spindle_c = 0;      ///< c = R κ
    double ell = 0;            ///< |L − V| (infinite for a light at infinity; the spindle terms are then unused)
    glm::dvec3 axis{0.0};      ///< (L − V)/ℓ
    glm::dvec3 mid{0.0};       ///< (V + L)/2
    // A spot light's outer cone (set_spot_cone; `spot` false for every other light).
    bool spot = false;
    glm::dvec3 spot_axis{0.0, 0.0, -1.0};  ///< unit direction of travel of the spot's light
    double spot_cos = -1, spot_sin = 0;    ///< cos and sin of θ_outer + SNELL_SPOT_CULL_SLACK
    double band_abs = 0, band_rel = 0;     ///< a root's ownership band β = max(band_abs, band_rel·|V − P|) (§4.7)
};

CullFrame make_cull_frame(const glm::dvec3& v, const glm::dvec3& l, double eta, bool l_at_infinity = false);

/// A spot light's outer cone as the culls see it: no light leaves the spot's position more than `outer` (radians)
/// from `axis`, the unit direction of travel (the glTF falloff is exactly 0 there, scene.h spot_falloff).
struct SpotCone {
    glm::dvec3 axis{0.0, 0.0, -1.0};
    double outer = 0.7853981633974483;
};

/// Arms the spot-cone cull of frame `f` (whose L is the spot's position) for the spot `s`; `eps_len` is the query's
/// ε_len (the ownership band's floor).
void set_spot_cone(CullFrame& f, const SpotCone& s, double eps_len);

/// Angles of a bounding sphere seen from V and L (method.md §6.1).
struct SphereView {
    bool contains = false;  ///< V or L inside the sphere: no cone test may cull
    glm::dvec3 v_hat{0.0}, l_hat{0.0};
    double sin_v = 0, cos_v = 1;  ///< θ_V = asin(r/|V − C|), kept as its sine and cosine (no trigonometry)
    double sin_l = 0, cos_l = 1;  ///< θ_L likewise
};

SphereView view_sphere(const CullFrame& f, const glm::dvec3& center, double radius);

/// §6.2 cone sidedness: no normal of the cone can have L outside and V inside.
bool cull_cone_sidedness(const SphereView& s, const NormalCone& cone);
/// §6.3 critical-angle cone.
bool cull_critical_angle(const CullFrame& f, const SphereView& s, const NormalCone& cone);
/// §6.4 spindle for nodes: capsule distance and the bounding-sphere cone test. For a light at infinity the spindle
/// becomes the cone of half-angle δ_max about ω_L with apex V (angle(w_V, −ω_L) ≤ δ_max) and only the cone test runs.
bool cull_spindle_node(const CullFrame& f, const SphereView& s, const glm::dvec3& center, double radius);
/// §6.4 exact sphere-versus-spindle distance test (triangles); for a light at infinity, the sphere against the cone
/// of half-angle δ_max about ω_L with apex V.
bool cull_spindle_exact(const CullFrame& f, const glm::dvec3& center, double radius);
/// §6.5 half-vector cone.
bool cull_half_vector_cone(const CullFrame& f, const SphereView& s, const NormalCone& cone);
/// §6.2 exact plane sidedness of a triangle: L above and V below its plane.
bool cull_plane_sidedness(const CullFrame& f, const SolverTriangle& t);
/// Spot cone (issue 14 item 2): the sphere, widened by the roots' ownership band and de-duplication radius, lies
/// beyond θ_outer + SNELL_SPOT_CULL_SLACK of the spot's axis as seen from L, so every root it holds has a spot
/// falloff of exactly 0 (and contributes nothing). False when the frame has no spot.
bool cull_spot_cone(const CullFrame& f, const glm::dvec3& center, double radius);

/// Distance from p to the segment [a, b].
double point_segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b);

}  // namespace snell::solver
