#include "mesh/primitives.h"
#include "spatial/aabb_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

using namespace lwr;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The reference: every triangle, no tree.
RayHit brute_force(const Points& V, const Faces& F, const Vec3& o, const Vec3& d, double t_max = kInf) {
    RayHit best;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        double t;
        Vec3 bary;
        if (ray_triangle(o, d, V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), t, bary) && t <= t_max && t < best.t) {
            best.face = static_cast<int>(f);
            best.t = t;
            best.bary = bary;
        }
    }
    return best;
}

Vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// Rays from outside and inside the mesh's box in random directions: the tree's first hit is the
// brute force's (the same t; the same face unless two faces are met at that t), and the hit lies on
// the face at the barycentric coordinates it reports.
void expect_matches_brute_force(const MeshArrays& m, int rays, unsigned seed) {
    const AabbTree tree(m.V, m.F);
    const Vec3 lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    int hits = 0;
    for (int i = 0; i < rays; ++i) {
        const Vec3 o = lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
        // Half the rays aim at a vertex, so most of them hit.
        const Vec3 d = i % 2 ? random_unit(rng) : (m.V.row((i * 7919) % m.V.rows()).transpose() - o) * 0.37;
        const RayHit ref = brute_force(m.V, m.F, o, d);
        const RayHit got = tree.ray_cast(o, d);
        ASSERT_EQ(got.face < 0, ref.face < 0) << "ray " << i;
        if (ref.face < 0) {
            EXPECT_EQ(got.t, kInf);
            continue;
        }
        ++hits;
        // Equal up to rounding (two triangles sharing the hit point may both report it).
        ASSERT_NEAR(got.t, ref.t, 1e-12 * ref.t) << "ray " << i;
        const Vec3 a = m.V.row(m.F(got.face, 0)), b = m.V.row(m.F(got.face, 1)), c = m.V.row(m.F(got.face, 2));
        EXPECT_NEAR((got.bary[0] * a + got.bary[1] * b + got.bary[2] * c - (o + got.t * d)).norm(), 0,
                    1e-9 * (1 + (hi - lo).norm()));
        EXPECT_NEAR(got.bary.sum(), 1, 1e-12);
        // Stopping just before the hit finds nothing nearer; just after, the same hit.
        if (ref.t > 0) {
            EXPECT_EQ(tree.ray_cast(o, d, 0.999 * ref.t).face, -1);
        }
        EXPECT_NEAR(tree.ray_cast(o, d, 1.001 * ref.t).t, ref.t, 1e-12 * ref.t);
    }
    EXPECT_GT(hits, rays / 3);
}

}  // namespace

TEST(RayTriangle, HitsFromBothSidesAndMissesOtherwise) {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    double t = -1;
    Vec3 bary;
    ASSERT_TRUE(ray_triangle(Vec3(0.25, 0.5, 2), Vec3(0, 0, -1), a, b, c, t, bary));
    EXPECT_DOUBLE_EQ(t, 2);
    EXPECT_NEAR((bary - Vec3(0.25, 0.25, 0.5)).norm(), 0, 1e-15);
    // From below (the back side), with a direction that is not of unit length: t in its units.
    ASSERT_TRUE(ray_triangle(Vec3(0.25, 0.5, -2), Vec3(0, 0, 4), a, b, c, t, bary));
    EXPECT_DOUBLE_EQ(t, 0.5);
    // Beside the triangle, behind the origin, along its plane, and on a triangle with no area.
    EXPECT_FALSE(ray_triangle(Vec3(0.75, 0.75, 2), Vec3(0, 0, -1), a, b, c, t, bary));
    EXPECT_FALSE(ray_triangle(Vec3(0.25, 0.25, 2), Vec3(0, 0, 1), a, b, c, t, bary));
    EXPECT_FALSE(ray_triangle(Vec3(-1, 0.25, 0), Vec3(1, 0, 0), a, b, c, t, bary));
    EXPECT_FALSE(ray_triangle(Vec3(0.5, 0, 1), Vec3(0, 0, -1), a, b, Vec3(2, 0, 0), t, bary));
    // An origin on the triangle is a hit at t = 0.
    ASSERT_TRUE(ray_triangle(Vec3(0.2, 0.2, 0), Vec3(0.3, -0.1, 1), a, b, c, t, bary));
    EXPECT_EQ(t, 0);
}

TEST(AabbTreeRayCast, MatchesBruteForceOnSphereAndTorus) {
    expect_matches_brute_force(icosphere(4), 3000, 3);
    expect_matches_brute_force(torus(1.0, 0.3, 60, 24), 3000, 5);
}

TEST(AabbTreeRayCast, MatchesBruteForceOnRandomSoup) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1), small(-0.1, 0.1);
    MeshArrays m;
    m.V.resize(3000, 3);
    m.F.resize(1000, 3);
    for (int t = 0; t < 1000; ++t) {
        const Vec3 centre(u(rng), u(rng), u(rng));
        for (int k = 0; k < 3; ++k) m.V.row(3 * t + k) = centre + Vec3(small(rng), small(rng), small(rng));
        m.F.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
    }
    expect_matches_brute_force(m, 3000, 9);
}

TEST(AabbTreeRayCast, FirstHitOfASphereFromOutsideAndInside) {
    const MeshArrays m = icosphere(5);
    const AabbTree tree(m.V, m.F);
    std::mt19937 rng(1);
    for (int i = 0; i < 500; ++i) {
        const Vec3 d = random_unit(rng);
        // From outside toward the centre: the near side, about 2 away.
        const RayHit outside = tree.ray_cast(3 * d, -d);
        ASSERT_GE(outside.face, 0);
        EXPECT_NEAR(outside.t, 2, 2e-3);
        // From the centre: the sphere's inside, about 1 away; a ray away from it misses.
        const RayHit inside = tree.ray_cast(Vec3::Zero(), d);
        ASSERT_GE(inside.face, 0);
        EXPECT_NEAR(inside.t, 1, 2e-3);
        EXPECT_EQ(tree.ray_cast(3 * d, d).face, -1);
    }
}

TEST(AabbTreeRayCast, AxisParallelRaysOnAGridHitEverywhereIncludingEdgesAndVertices) {
    // Directions with zero components take the parallel-slab path; rays through the grid's
    // vertices and edge midpoints must not slip between two triangles.
    const int n = 16;
    const MeshArrays m = grid(n, n);
    const AabbTree tree(m.V, m.F);
    for (int i = 0; i <= 2 * n; ++i)
        for (int j = 0; j <= 2 * n; ++j) {
            const Vec3 o(i / (2.0 * n), j / (2.0 * n), 1.5);
            const RayHit down = tree.ray_cast(o, Vec3(0, 0, -1));
            ASSERT_GE(down.face, 0) << o.transpose();
            EXPECT_EQ(down.t, 1.5);
            EXPECT_EQ(tree.ray_cast(o, Vec3(0, 0, 1)).face, -1);
        }
    // Along the grid's plane: it lies in every triangle's plane, so nothing is hit.
    EXPECT_EQ(tree.ray_cast(Vec3(-1, 0.5, 0), Vec3(1, 0, 0)).face, -1);
    // Outside the grid's box across a zero component: the box test refuses it at once.
    EXPECT_EQ(tree.ray_cast(Vec3(2, 0.5, 1), Vec3(0, 0, -1)).face, -1);
}

TEST(AabbTreeRayCast, RejectsBadRays) {
    const MeshArrays m = icosphere(1);
    const AabbTree tree(m.V, m.F);
    EXPECT_THROW(tree.ray_cast(Vec3(0, 0, NAN), Vec3(0, 0, 1)), std::invalid_argument);
    EXPECT_THROW(tree.ray_cast(Vec3(0, 0, 0), Vec3(0, kInf, 1)), std::invalid_argument);
    EXPECT_THROW(tree.ray_cast(Vec3(0, 0, 0), Vec3(0, 0, 0)), std::invalid_argument);
    EXPECT_THROW(tree.ray_cast(Vec3(0, 0, 3), Vec3(0, 0, -1), -1), std::invalid_argument);
    EXPECT_THROW(tree.ray_cast(Vec3(0, 0, 3), Vec3(0, 0, -1), NAN), std::invalid_argument);
    // A tiny direction is a direction: t grows to match.
    const RayHit hit = tree.ray_cast(Vec3(0, 0, 3), Vec3(0, 0, -1e-200));
    ASSERT_GE(hit.face, 0);
    EXPECT_NEAR(hit.t * 1e-200, 2, 0.2);
}

TEST(AabbTreeRayCast, ThreadsShareOneTree) {
    const MeshArrays m = torus(1.0, 0.3, 80, 30);
    const AabbTree tree(m.V, m.F);
    auto sum = [&](int i) {
        double s = 0;
        for (int j = 0; j < 2000; ++j) {
            const double a = 0.003 * j + i;
            const RayHit h =
                tree.ray_cast(Vec3(3 * std::cos(a), 3 * std::sin(a), 0.1 * i), Vec3(-std::cos(a), -std::sin(a), 0));
            s += h.face >= 0 ? h.t + h.face : -1;
        }
        return s;
    };
    std::vector<double> results(4);
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i) threads.emplace_back([&, i] { results[i] = sum(i); });
    for (auto& t : threads) t.join();
    for (int i = 0; i < 4; ++i) EXPECT_EQ(results[i], sum(i));
}
