// Interval arithmetic with outward rounding for the guaranteed (Krawczyk) oracle. Each operation rounds to
// nearest and then widens both ends by one ulp, which encloses the exact result (IEEE operations are accurate
// to half an ulp). GLSL has no directed rounding, one reason this oracle is CPU-only (method.md §5.1).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace snell::solver {

struct Interval {
    double lo = 0, hi = 0;

    Interval() = default;
    Interval(double v) : lo(v), hi(v) {}  // NOLINT: points convert implicitly
    Interval(double a, double b) : lo(a), hi(b) {}

    static Interval widen(double a, double b) {
        return {std::nextafter(a, -std::numeric_limits<double>::infinity()),
                std::nextafter(b, std::numeric_limits<double>::infinity())};
    }
    double mid() const { return 0.5 * (lo + hi); }
    double width() const { return hi - lo; }
    bool contains(double v) const { return lo <= v && v <= hi; }
    bool valid() const { return lo <= hi && std::isfinite(lo) && std::isfinite(hi); }
};

inline Interval operator+(Interval a, Interval b) { return Interval::widen(a.lo + b.lo, a.hi + b.hi); }
inline Interval operator-(Interval a, Interval b) { return Interval::widen(a.lo - b.hi, a.hi - b.lo); }
inline Interval operator-(Interval a) { return {-a.hi, -a.lo}; }
inline Interval operator*(Interval a, Interval b) {
    double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return Interval::widen(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
}
/// Division; the caller guarantees 0 ∉ b (an interval containing 0 yields the whole line).
inline Interval operator/(Interval a, Interval b) {
    if (b.lo <= 0 && b.hi >= 0)
        return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    double p[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
    return Interval::widen(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
}
inline Interval sqr(Interval a) {
    double l = a.lo * a.lo, h = a.hi * a.hi;
    if (a.lo <= 0 && a.hi >= 0) return {0.0, std::nextafter(std::max(l, h), std::numeric_limits<double>::infinity())};
    return Interval::widen(std::min(l, h), std::max(l, h));
}
inline Interval sqrt(Interval a) {
    return Interval::widen(std::sqrt(std::max(0.0, a.lo)), std::sqrt(std::max(0.0, a.hi)));
}
inline Interval intersect(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

/// A 3-vector of intervals.
struct IVec3 {
    Interval x, y, z;
};

inline IVec3 operator+(const IVec3& a, const IVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline IVec3 operator-(const IVec3& a, const IVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline IVec3 operator*(Interval s, const IVec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline IVec3 operator/(const IVec3& a, Interval s) { return {a.x / s, a.y / s, a.z / s}; }
inline Interval dot(const IVec3& a, const IVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Interval length(const IVec3& a) { return sqrt(sqr(a.x) + sqr(a.y) + sqr(a.z)); }

}  // namespace snell::solver
