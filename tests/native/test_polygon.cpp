#include "mesh/polygon.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <set>

using namespace lwr;

namespace {

// Checks that the triangles tile the polygon without folding: each turns the polygon's way
// (positive area along `normal`), every corner is used, and the areas add up to the polygon's.
void expect_tiles(const std::vector<Vec3>& P, const Vec3& normal) {
    const auto tris = triangulate_polygon(P);
    ASSERT_EQ(tris.size(), P.size() - 2);
    double area = 0, polygon = 0;
    std::set<int> used;
    for (const auto& t : tris) {
        const double a = 0.5 * (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]).dot(normal);
        EXPECT_GT(a, 0) << "folded triangle " << t[0] << " " << t[1] << " " << t[2];
        area += a;
        used.insert(t.begin(), t.end());
    }
    for (size_t i = 0; i < P.size(); ++i) polygon += 0.5 * P[i].cross(P[(i + 1) % P.size()]).dot(normal);
    EXPECT_NEAR(area, polygon, 1e-12 * std::abs(polygon));
    EXPECT_EQ(used.size(), P.size());
}

}  // namespace

TEST(Polygon, ConvexPolygonGetsTheFan) {
    const std::vector<Vec3> P = {{0, 0, 0}, {1, 0, 0}, {1.5, 1, 0}, {0.5, 2, 0}, {-0.5, 1, 0}};
    const auto tris = triangulate_polygon(P);
    ASSERT_EQ(tris.size(), 3u);
    for (size_t k = 0; k < tris.size(); ++k) EXPECT_EQ(tris[k], (std::array<int, 3>{0, int(k) + 1, int(k) + 2}));
    expect_tiles(P, {0, 0, 1});
}

TEST(Polygon, NonConvexPolygonsNeverFold) {
    // An L, a chevron whose notch is its last corner (the fan from the first corner folds over
    // it), and a comb.
    expect_tiles({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}}, {0, 0, 1});
    expect_tiles({{2, 0, 0}, {1, 2, 0}, {0, 0, 0}, {1, 0.5, 0}}, {0, 0, 1});
    std::vector<Vec3> comb = {{0, -1, 0}, {5, -1, 0}};
    for (int i = 5; i >= 0; --i) comb.push_back({double(i), i % 2 ? 3.0 : 0.5, 0});
    expect_tiles(comb, {0, 0, 1});
}

TEST(Polygon, WorksInAnyPlaneAndEitherTurn) {
    // The L turned clockwise (its normal flips) and tilted out of every coordinate plane.
    std::vector<Vec3> L = {{0, 0, 0}, {0, 2, 0}, {1, 2, 0}, {1, 1, 0}, {2, 1, 0}, {2, 0, 0}};
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).toRotationMatrix();
    for (Vec3& p : L) p = R * p + Vec3(5, -3, 2);
    expect_tiles(L, R * Vec3(0, 0, -1));
}

TEST(Polygon, PolygonWithoutAreaGetsTheFan) {
    const auto tris = triangulate_polygon({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
    ASSERT_EQ(tris.size(), 2u);
    EXPECT_EQ(tris[0], (std::array<int, 3>{0, 1, 2}));
}
