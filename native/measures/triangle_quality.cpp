#include "measures/triangle_quality.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lwr {

namespace {

// atan2 of |u x v| and u.v stays accurate for angles near 0 and 180 degrees.
double angle_between(const Vec3& u, const Vec3& v) { return std::atan2(u.cross(v).norm(), u.dot(v)) * (180.0 / M_PI); }

}  // namespace

std::array<double, 3> triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, bc = c - b, ca = a - c;
    if (ab.squaredNorm() == 0 || bc.squaredNorm() == 0 || ca.squaredNorm() == 0) {
        // Coincident corners: call the triangle fully degenerate.
        return {0.0, 0.0, 180.0};
    }
    const double alpha = angle_between(ab, -ca);
    const double beta = angle_between(bc, -ab);
    return {alpha, beta, std::max(0.0, 180.0 - alpha - beta)};
}

AngleRange triangle_angle_range(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, bc = c - b, ca = a - c;
    if (ab.squaredNorm() == 0 || bc.squaredNorm() == 0 || ca.squaredNorm() == 0) return {0.0, 180.0};
    // At every corner |u x v| is twice the area, so the angles atan2(2 area, u.v) order as the
    // corners' dot products do, reversed: two atan2 and one cross product give both ends.
    const double twice_area = ab.cross(ca).norm();
    const auto [lo, hi] = std::minmax({-ab.dot(ca), -bc.dot(ab), -ca.dot(bc)});
    return {std::atan2(twice_area, hi) * (180.0 / M_PI), std::atan2(twice_area, lo) * (180.0 / M_PI)};
}

double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
    // triangle_angle_range()'s lower end without the atan2 of the upper one.
    const Vec3 ab = b - a, bc = c - b, ca = a - c;
    if (ab.squaredNorm() == 0 || bc.squaredNorm() == 0 || ca.squaredNorm() == 0) return 0.0;
    const double twice_area = ab.cross(ca).norm();
    return std::atan2(twice_area, std::max({-ab.dot(ca), -bc.dot(ab), -ca.dot(bc)})) * (180.0 / M_PI);
}

namespace {

// q from the side lengths and the area.
double quality_from(double la, double lb, double lc, double area) {
    const double half_perimeter = 0.5 * (la + lb + lc);
    const double longest = std::max({la, lb, lc});
    return half_perimeter > 0 ? 6.0 / std::sqrt(3.0) * area / (half_perimeter * longest) : 0.0;
}

}  // namespace

double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
    return quality_from((c - b).norm(), (a - c).norm(), (b - a).norm(), 0.5 * (b - a).cross(c - a).norm());
}

TriangleShape triangle_shape(const Vec3& a, const Vec3& b, const Vec3& c) {
    const double la = (c - b).norm(), lb = (a - c).norm(), lc = (b - a).norm();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double half_perimeter = 0.5 * (la + lb + lc);
    TriangleShape s;
    s.q = quality_from(la, lb, lc, area);
    const double denom = 8.0 * (half_perimeter - la) * (half_perimeter - lb) * (half_perimeter - lc);
    s.ar = denom > 0 ? la * lb * lc / denom : std::numeric_limits<double>::infinity();
    const AngleRange range = triangle_angle_range(a, b, c);
    s.min_angle = range.min;
    s.max_angle = range.max;
    return s;
}

}  // namespace lwr
