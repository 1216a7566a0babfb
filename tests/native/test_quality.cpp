#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "mesh/primitives.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lwr;

TEST(TriangleQuality, EquilateralIsOne) {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(3.0) / 2, 0);
    const TriangleShape s = triangle_shape(a, b, c);
    EXPECT_NEAR(s.q, 1.0, 1e-12);
    EXPECT_NEAR(s.ar, 1.0, 1e-12);
    EXPECT_NEAR(s.min_angle, 60.0, 1e-10);
    EXPECT_NEAR(s.max_angle, 60.0, 1e-10);
}

TEST(TriangleQuality, RightIsoscelesAndDegenerate) {
    const TriangleShape s = triangle_shape({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_NEAR(s.min_angle, 45.0, 1e-10);
    EXPECT_NEAR(s.max_angle, 90.0, 1e-10);
    // Q = 6/sqrt3 * 0.5 / ((1 + 1 + sqrt2)/2 * sqrt2)
    EXPECT_NEAR(s.q, 6 / std::sqrt(3.0) * 0.5 / ((2 + std::sqrt(2.0)) / 2 * std::sqrt(2.0)), 1e-12);
    const TriangleShape d = triangle_shape({0, 0, 0}, {1, 0, 0}, {2, 0, 0});
    EXPECT_EQ(d.q, 0.0);
    EXPECT_TRUE(std::isinf(d.ar));
    EXPECT_NEAR(d.min_angle, 0.0, 1e-12);
    EXPECT_NEAR(d.max_angle, 180.0, 1e-10);
}

TEST(Quality, IcosphereIsRegularAndGood) {
    const MeshArrays m = icosphere(3);
    const QualityReport r = quality(m.V, m.F);
    EXPECT_EQ(r.faces, 20 * 64);
    EXPECT_GT(r.angle_min, 50.0);
    EXPECT_EQ(r.small_angle_percent, 0.0);
    // 12 valence-5 corners, the rest valence 6: all regular.
    EXPECT_DOUBLE_EQ(r.regular_percent, 100.0);
}

TEST(Quality, RejectsIndexOutOfRange) {
    MeshArrays m = grid(1, 1);
    m.F(0, 0) = 7;
    EXPECT_THROW(quality(m.V, m.F), std::invalid_argument);
}
