// The paper's per-triangle measures (Sec. 4.1), the one place each formula lives.
#pragma once

#include "mesh/types.h"

namespace lwr {

//! The paper's threshold for a "small" angle, in degrees.
constexpr double kSmallAngleDeg = 30.0;

struct TriangleShape {
    double q;          //!< 6/sqrt(3) * A / (p h): 1 for equilateral, 0 for degenerate
    double ar;         //!< abc / (8 (S-a)(S-b)(S-c)): 1 for equilateral, inf for degenerate
    double min_angle;  //!< degrees
    double max_angle;  //!< degrees
};

TriangleShape triangle_shape(const Vec3& a, const Vec3& b, const Vec3& c);

//! TriangleShape::q alone (no angles: the quality pass needs only this).
double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c);

//! The three interior angles in degrees, at a, b and c.
std::array<double, 3> triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c);

//! Smallest interior angle in degrees (0 for a degenerate triangle).
double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c);

//! Below this smallest angle (degrees) a triangle has no area to speak of: its corners are
//! collinear, or two coincide, up to rounding. No output of the pipeline may keep one.
constexpr double kDegenerateAngleDeg = 1e-3;

//! Whether triangle (a, b, c) is degenerate (smallest angle below kDegenerateAngleDeg).
inline bool is_degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    return !(triangle_min_angle(a, b, c) >= kDegenerateAngleDeg);
}

//! Smallest and largest interior angle in degrees (0 and 180 for a degenerate triangle).
struct AngleRange {
    double min, max;
};
AngleRange triangle_angle_range(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace lwr
