#include "io/mesh_io.h"
#include "measures/hausdorff.h"
#include "spatial/aabb_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>

using namespace lwr;

namespace {

// The reference: every triangle, no tree.
ClosestPoint brute_force(const Points& V, const Faces& F, const Vec3& q) {
    ClosestPoint best;
    best.sq_distance = std::numeric_limits<double>::infinity();
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
        Vec3 bary;
        const Vec3 p = closest_point_on_triangle(q, V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2)), bary);
        const double d = (p - q).squaredNorm();
        if (d < best.sq_distance) best = {p, static_cast<int>(t), d, bary};
    }
    return best;
}

void expect_matches_brute_force(const Points& V, const Faces& F, const std::vector<Vec3>& queries) {
    const AabbTree tree(V, F);
    for (const Vec3& q : queries) {
        const ClosestPoint ref = brute_force(V, F, q);
        const ClosestPoint got = tree.closest_point(q);
        ASSERT_NEAR(got.sq_distance, ref.sq_distance, 1e-12 * std::max(1.0, ref.sq_distance)) << q.transpose();
        ASSERT_GE(got.face, 0);
        // The reported point lies on the reported face at the reported barycentric coordinates.
        const Vec3 a = V.row(F(got.face, 0)), b = V.row(F(got.face, 1)), c = V.row(F(got.face, 2));
        EXPECT_NEAR((got.bary[0] * a + got.bary[1] * b + got.bary[2] * c - got.point).norm(), 0, 1e-9);
        EXPECT_NEAR((got.point - q).squaredNorm(), got.sq_distance, 1e-12 * std::max(1.0, got.sq_distance));
        // A hint, right or wrong, does not change the answer.
        EXPECT_EQ(tree.closest_point(q, got.sq_distance).sq_distance, got.sq_distance);
        EXPECT_EQ(tree.closest_point(q, 0.5 * got.sq_distance).sq_distance, got.sq_distance);
        EXPECT_EQ(tree.closest_point(q, 4 * got.sq_distance + 1).sq_distance, got.sq_distance);
        // A bound at least the distance gives the unbounded answer itself, ties included (ErrorBound
        // relies on it).
        for (const double bound : {got.sq_distance, got.sq_distance * (1 + 1e-9), 4 * got.sq_distance + 1}) {
            const ClosestPoint b = tree.closest_point(q, bound);
            EXPECT_EQ(b.face, got.face);
            EXPECT_EQ(b.point, got.point);
            EXPECT_EQ(b.bary, got.bary);
        }
        // So does a starting face: the nearest, any other, or none (out of range).
        const int m = static_cast<int>(F.rows());
        for (const int hint : {got.face, (got.face * 7919 + 13) % m, m / 2, -1, m}) {
            const ClosestPoint near = tree.closest_point_near(q, hint);
            EXPECT_EQ(near.sq_distance, got.sq_distance) << "hint " << hint;
            ASSERT_GE(near.face, 0);
            EXPECT_NEAR((near.point - q).squaredNorm(), near.sq_distance, 1e-12 * std::max(1.0, near.sq_distance));
        }
    }
}

// Icosahedron subdivided `levels` times, projected onto the unit sphere.
void sphere(int levels, Points& V, Faces& F) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<int, int>, int> mid;
        const auto midpoint = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            const auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back(0.5 * (v[a] + v[b]));
            return mid[key] = static_cast<int>(v.size()) - 1;
        };
        std::vector<std::array<int, 3>> g;
        for (const auto& [a, b, c] : f) {
            const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            g.insert(g.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
        }
        f = g;
    }
    V.resize(v.size(), 3);
    for (size_t i = 0; i < v.size(); ++i) V.row(i) = v[i].normalized();
    F.resize(f.size(), 3);
    for (size_t i = 0; i < f.size(); ++i) F.row(i) << f[i][0], f[i][1], f[i][2];
}

void square(double x0, double x1, Points& V, Faces& F) {
    V.resize(4, 3);
    V << x0, 0, 0, x1, 0, 0, x1, 1, 0, x0, 1, 0;
    F.resize(2, 3);
    F << 0, 1, 2, 0, 2, 3;
}

}  // namespace

TEST(ClosestPointOnTriangle, RegionsAndDegenerateTriangles) {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    Vec3 bary;
    EXPECT_EQ(closest_point_on_triangle(Vec3(0.25, 0.25, 3), a, b, c, bary), Vec3(0.25, 0.25, 0));
    EXPECT_NEAR((bary - Vec3(0.5, 0.25, 0.25)).norm(), 0, 1e-15);
    EXPECT_EQ(closest_point_on_triangle(Vec3(-1, -1, 1), a, b, c, bary), a);
    EXPECT_EQ(closest_point_on_triangle(Vec3(2, -1, 0), a, b, c, bary), b);
    EXPECT_EQ(closest_point_on_triangle(Vec3(0.5, -2, 0), a, b, c, bary), Vec3(0.5, 0, 0));
    EXPECT_EQ(closest_point_on_triangle(Vec3(1, 1, 0), a, b, c, bary), Vec3(0.5, 0.5, 0));
    // Collinear and collapsed triangles give finite answers on the segment or point.
    const Vec3 p = closest_point_on_triangle(Vec3(0.5, 1, 0), a, b, Vec3(2, 0, 0), bary);
    EXPECT_NEAR((p - Vec3(0.5, 0, 0)).norm(), 0, 1e-15);
    EXPECT_NEAR(bary.sum(), 1, 1e-15);
    EXPECT_EQ(closest_point_on_triangle(Vec3(3, 4, 5), b, b, b, bary), b);
}

// n small triangles scattered through [-1, 1]^3.
void random_soup(int n, std::mt19937& rng, Points& V, Faces& F) {
    std::uniform_real_distribution<double> u(-1, 1), small(-0.1, 0.1);
    V.resize(3 * n, 3);
    F.resize(n, 3);
    for (int t = 0; t < n; ++t) {
        const Vec3 centre(u(rng), u(rng), u(rng));
        for (int k = 0; k < 3; ++k) V.row(3 * t + k) = centre + Vec3(small(rng), small(rng), small(rng));
        F.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
    }
}

TEST(AabbTree, MatchesBruteForceOnRandomSoup) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    Points V;
    Faces F;
    random_soup(1000, rng, V, F);
    std::vector<Vec3> queries;
    for (int i = 0; i < 3000; ++i) queries.emplace_back(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
    expect_matches_brute_force(V, F, queries);
}

// within_face() names a triangle within the bound exactly when the nearest lies within it, the
// last query's triangle or not.
TEST(AabbTree, WithinFaceNamesATriangleWithinTheBound) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    Points V;
    Faces F;
    random_soup(500, rng, V, F);
    const AabbTree tree(V, F);
    int yes = 0, no = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 q(1.2 * u(rng), 1.2 * u(rng), 1.2 * u(rng));
        const double nearest = brute_force(V, F, q).sq_distance, sq = 0.01 * std::abs(u(rng));
        const int f = tree.within_face(q, sq);
        ASSERT_EQ(f >= 0, nearest <= sq) << q.transpose();
        ASSERT_EQ(tree.within(q, sq), f >= 0);
        if (f < 0) {
            ++no;
            continue;
        }
        ++yes;
        Vec3 bary;
        const Vec3 p = closest_point_on_triangle(q, V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)), bary);
        EXPECT_LE((p - q).squaredNorm(), sq * (1 + 1e-12));
    }
    EXPECT_GT(yes, 100);
    EXPECT_GT(no, 100);
}

TEST(AabbTree, FloatBoxesMissNoTriangleFarFromTheOrigin) {
    // Boxes are stored in float: at coordinates float cannot hold (a mesh far from the origin,
    // triangles much smaller than a float step there) each box must still hold its triangle,
    // or a query on a corner misses the distance 0.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    const Vec3 offset(12345.678901, -9876.54321, 31415.9265);
    Points V(600, 3);
    Faces F(200, 3);
    for (int t = 0; t < 200; ++t) {
        const Vec3 centre = offset + 0.01 * Vec3(u(rng), u(rng), u(rng));
        for (int k = 0; k < 3; ++k) V.row(3 * t + k) = centre + 1e-6 * Vec3(u(rng), u(rng), u(rng));
        F.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
    }
    const AabbTree tree(V, F);
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
        const Vec3 q = V.row(i);
        EXPECT_EQ(tree.closest_point(q).sq_distance, 0) << i;
        EXPECT_TRUE(tree.within(q, 0)) << i;
    }
    std::vector<Vec3> queries;
    for (int i = 0; i < 500; ++i) queries.push_back(offset + 0.012 * Vec3(u(rng), u(rng), u(rng)));
    expect_matches_brute_force(V, F, queries);
}

TEST(AabbTree, MatchesBruteForceOnLionHead) {
    const std::string path = LWR_MESH_DIR "/lion-head.off";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    const MeshArrays m = read_mesh(path);
    const Vec3 lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.2, 1.2);
    std::vector<Vec3> queries;
    for (int i = 0; i < 2000; ++i) queries.push_back(lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo));
    // Points right on or next to the surface, where ties between faces are common.
    for (int i = 0; i < 1000; ++i)
        queries.push_back(m.V.row((i * 7919) % m.V.rows()).transpose() + 1e-4 * Vec3(u(rng), u(rng), u(rng)));
    expect_matches_brute_force(m.V, m.F, queries);
}

TEST(AabbTree, AnswersDoNotDependOnTheQueryBefore) {
    // Each thread's last answer is tried first: a query must get the same answer, ties and
    // bounds included, after a query next to it, far from it or on another tree.
    const std::string path = LWR_MESH_DIR "/lion-head.off";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    const MeshArrays m = read_mesh(path);
    const AabbTree tree(m.V, m.F), other(m.V, m.F);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    const double scale = 1e-3 * (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
    std::vector<Vec3> queries;  // on and next to the surface: vertices (ties), edge midpoints
    for (int i = 0; i < 600; ++i) {
        const int f = (i * 7919) % static_cast<int>(m.F.rows());
        const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1));
        queries.push_back(i % 3 == 0   ? a
                          : i % 3 == 1 ? Vec3(0.5 * (a + b))
                                       : Vec3(a + scale * Vec3(u(rng), u(rng), u(rng))));
    }
    std::vector<ClosestPoint> fresh(queries.size());
    std::vector<char> near(queries.size());
    for (size_t i = 0; i < queries.size(); ++i) {  // a new thread has made no query before
        std::thread([&] { fresh[i] = tree.closest_point(queries[i]); }).join();
        std::thread([&] { near[i] = tree.within(queries[i], scale * scale); }).join();
    }
    for (size_t i = 0; i < queries.size(); ++i) {
        const Vec3& q = queries[i];
        // Before: a query elsewhere, and next to q inside each face at q's vertex (all at
        // distance 0 from a vertex query: a last answer the search must not prefer).
        std::vector<Vec3> befores = {queries[(i + 1) % queries.size()], queries[(i * 31 + 7) % queries.size()]};
        const int v = m.F((i * 7919) % static_cast<int>(m.F.rows()), 0);
        for (Eigen::Index g = 0; i % 3 == 0 && g < m.F.rows(); ++g)
            if (m.F(g, 0) == v || m.F(g, 1) == v || m.F(g, 2) == v)
                befores.push_back(
                    0.99 * q + 0.01 * (m.V.row(m.F(g, 0)) + m.V.row(m.F(g, 1)) + m.V.row(m.F(g, 2))).transpose() / 3);
        for (const Vec3& before : befores) {
            other.closest_point(q);  // another tree's answer in between
            const ClosestPoint alone = tree.closest_point(q);
            ASSERT_EQ(alone.face, fresh[i].face) << i;
            tree.closest_point(before);
            const ClosestPoint got = tree.closest_point(q);
            ASSERT_EQ(got.face, fresh[i].face) << i;
            ASSERT_EQ(got.point, fresh[i].point) << i;
            ASSERT_EQ(got.bary, fresh[i].bary) << i;
            ASSERT_EQ(got.sq_distance, fresh[i].sq_distance) << i;
            // A bound below the distance, and one above it.
            tree.closest_point(before);
            ASSERT_EQ(tree.closest_point(q, 0.5 * fresh[i].sq_distance).face, fresh[i].face) << i;
            tree.closest_point(before);
            ASSERT_EQ(tree.closest_point(q, 4 * fresh[i].sq_distance + scale * scale).face, fresh[i].face) << i;
            tree.closest_point(before);
            ASSERT_EQ(tree.within(q, scale * scale), near[i] != 0) << i;
        }
    }
}

TEST(AabbTree, QueriesOnTheMeshKeepTheHintAtDistanceZero) {
    // Points on the mesh (vertices, edge midpoints, points projected onto a face), hinted with
    // every face: a hint at distance 0 is the answer, exactly as its own closest point, as
    // nothing is strictly nearer; another hint gives some face at distance 0.
    Points V;
    Faces F;
    sphere(2, V, F);
    const AabbTree tree(V, F);
    std::vector<Vec3> queries;
    for (Eigen::Index f = 0; f < F.rows(); f += 7) {
        const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
        Vec3 bary;
        queries.push_back(a);
        queries.push_back(0.5 * (a + b));
        queries.push_back(closest_point_on_triangle(1.3 * (a + b + c) / 3, a, b, c, bary));
    }
    int zero_hints = 0;
    for (const Vec3& q : queries)
        for (int hint = 0; hint < F.rows(); ++hint) {
            Vec3 bary;
            const Vec3 own =
                closest_point_on_triangle(q, V.row(F(hint, 0)), V.row(F(hint, 1)), V.row(F(hint, 2)), bary);
            const ClosestPoint got = tree.closest_point_near(q, hint);
            if ((own - q).squaredNorm() == 0) {
                ++zero_hints;
                ASSERT_EQ(got.face, hint);
                ASSERT_EQ(got.point, own);
                ASSERT_EQ(got.bary, bary);
                ASSERT_EQ(got.sq_distance, 0);
            } else {
                ASSERT_LE(got.sq_distance, (own - q).squaredNorm());
            }
            const ClosestPoint any = tree.closest_point(q);
            ASSERT_EQ(tree.closest_point(q).face, any.face);
            ASSERT_NEAR(any.sq_distance, brute_force(V, F, q).sq_distance, 1e-24);
        }
    EXPECT_GT(zero_hints, static_cast<int>(queries.size()));  // vertices and edges: several faces each
}

TEST(AabbTree, OutlivesItsInputAndIsThreadSafe) {
    Points V;
    Faces F;
    sphere(3, V, F);
    auto tree = std::make_unique<AabbTree>(V, F);
    const Points V0 = V;
    V.setZero();
    F.resize(0, 3);
    EXPECT_NEAR(tree->closest_point(Vec3(0, 0, 3)).sq_distance, 4.0, 1e-12);
    std::vector<double> results(4);
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i)
        threads.emplace_back([&, i] {
            double s = 0;
            for (int j = 0; j < 2000; ++j) s += tree->closest_point(Vec3(0.001 * j, 0.5, 1.5 + i)).sq_distance;
            results[i] = s;
        });
    for (auto& t : threads) t.join();
    for (int i = 0; i < 4; ++i) {
        double s = 0;
        for (int j = 0; j < 2000; ++j) s += tree->closest_point(Vec3(0.001 * j, 0.5, 1.5 + i)).sq_distance;
        EXPECT_EQ(results[i], s);
    }
}

TEST(AabbTree, RejectsBadMeshes) {
    Points V;
    Faces F;
    square(0, 1, V, F);
    EXPECT_THROW(AabbTree(V, Faces(0, 3)), std::invalid_argument);
    F(1, 2) = 4;
    EXPECT_THROW(AabbTree(V, F), std::invalid_argument);
    F(1, 2) = 3;
    V(2, 0) = NAN;
    EXPECT_THROW(AabbTree(V, F), std::invalid_argument);
}

TEST(AabbTree, DeepTreeOnManyTriangles) {
    // A million sliver triangles along a line: a degenerate layout must not hurt the build.
    const int n = 1 << 20;
    Points V(n + 2, 3);
    Faces F(n, 3);
    for (int i = 0; i < n + 2; ++i) V.row(i) << i * 1e-3, (i % 2) * 1e-3, 0;
    for (int i = 0; i < n; ++i) F.row(i) << i, i + 1, i + 2;
    const AabbTree tree(V, F);
    EXPECT_EQ(tree.face_count(), n);
    EXPECT_NEAR(tree.closest_point(Vec3(500.0, 0.0005, 2)).sq_distance, 4.0, 1e-9);
}

TEST(Hausdorff, SelfDistanceIsZero) {
    Points V;
    Faces F;
    sphere(3, V, F);
    // Zero up to the rounding of edge midpoints and face samples.
    EXPECT_LT(hausdorff_distance(V, F, V, F), 1e-14);
    EXPECT_LT(hausdorff_percent(V, F, V, F, {}, 0.01), 1e-12);
}

TEST(Hausdorff, OffsetSphere) {
    Points V;
    Faces F;
    sphere(4, V, F);  // 5120 faces, so the threaded path runs too
    Points W = V;
    for (Eigen::Index i = 0; i < W.rows(); ++i) W.row(i) *= 1.01;  // pushed out along the normals
    const double d = hausdorff_distance(V, F, W, F);
    EXPECT_NEAR(d, 0.01, 2e-4);
    EXPECT_EQ(hausdorff_distance(W, F, V, F), d);
    EXPECT_NEAR(hausdorff_distance(V, F, W, F, {}, 0.01), 0.01, 2e-4);
    const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
    EXPECT_DOUBLE_EQ(hausdorff_percent(V, F, W, F), 100 * d / diagonal);
    EXPECT_DOUBLE_EQ(hausdorff_percent(W, F, V, F), 100 * d / (1.01 * diagonal));
}

TEST(Hausdorff, ASpacingReadsAPeakOnACoarseEdge) {
    // A: the unit square but a notch from its top edge down to (0.3, 0.3), 0.2 wide there. B: the
    // whole square in two triangles. B -> A peaks on B's top edge at (0.3, 1), 0.1 * 0.99 from
    // the notch's sides, away from that edge's midpoint (inside A) and in a notch a tenth of a
    // face: vertices, midpoints and 10 samples per face read much less.
    Points A(7, 3), B(4, 3);
    A << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0.4, 1, 0, 0.3, 0.3, 0, 0.2, 1, 0, 0, 1, 0;
    B << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
    Faces FA(5, 3), FB(2, 3);
    FA << 0, 1, 4, 1, 2, 3, 1, 3, 4, 0, 4, 5, 0, 5, 6;
    FB << 0, 1, 2, 0, 2, 3;
    const double peak = 0.1 * 0.7 / std::sqrt(0.49 + 0.01);  // the side's distance at (0.3, 1)
    EXPECT_LT(hausdorff_distance(A, FA, B, FB), 0.8 * peak);
    const double spacing = 0.002;  // of the diagonal sqrt(2)
    EXPECT_NEAR(hausdorff_distance(A, FA, B, FB, {}, spacing), peak,
                0.25 * spacing * std::sqrt(2.0));  // edge points a quarter apart
}

TEST(Hausdorff, TwoSidedAndPercentUsesFirstMesh) {
    // B is the left half of A: A -> B is 0.5 (A's right corners), B -> A is 0.
    Points A, B;
    Faces FA, FB;
    square(0, 1, A, FA);
    square(0, 0.5, B, FB);
    EXPECT_DOUBLE_EQ(hausdorff_distance(A, FA, B, FB), 0.5);
    EXPECT_DOUBLE_EQ(hausdorff_distance(B, FB, A, FA), 0.5);
    EXPECT_DOUBLE_EQ(hausdorff_percent(A, FA, B, FB), 100 * 0.5 / std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(hausdorff_percent(B, FB, A, FA), 100 * 0.5 / std::sqrt(1.25));
    EXPECT_THROW(hausdorff_distance(A, FA, B, FB, {}, -1), std::invalid_argument);
    EXPECT_THROW(hausdorff_distance(A, FA, B, FB, {}, std::nan("")), std::invalid_argument);
    EXPECT_THROW(hausdorff_distance(A, Faces(0, 3), B, FB), std::invalid_argument);
}

TEST(AabbTree, MiddleSplitsGiveTheMedianTreesDistances) {
    // A sphere (an even layout) and a fan of triangles spaced exponentially along a line, where a
    // split at the middle leaves almost nothing on one side (the median split takes over there).
    Points S;
    Faces SF;
    sphere(3, S, SF);
    const int n = 2000;
    Points E(n + 2, 3);
    Faces EF(n, 3);
    for (int i = 0; i < n + 2; ++i) E.row(i) << std::pow(1.01, i), (i % 2) * 0.5, 0.1 * std::sin(i);
    for (int i = 0; i < n; ++i) EF.row(i) << i, i + 1, i + 2;
    std::mt19937 rng(3);
    for (const auto& [V, F] : {std::pair<const Points&, const Faces&>(S, SF), {E, EF}}) {
        const AabbTree median(V, F), middle(V, F, AabbTree::Split::Middle);
        ASSERT_EQ(middle.face_count(), F.rows());
        const Vec3 lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
        std::uniform_real_distribution<double> u(0, 1);
        for (int i = 0; i < 500; ++i) {
            const Vec3 q = lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo) * 1.2 - 0.1 * (hi - lo);
            const ClosestPoint ref = brute_force(V, F, q), got = middle.closest_point(q);
            EXPECT_EQ(got.sq_distance, median.closest_point(q).sq_distance) << q.transpose();
            EXPECT_NEAR(got.sq_distance, ref.sq_distance, 1e-12 * std::max(1.0, ref.sq_distance));
            EXPECT_EQ(middle.closest_point(q, 2 * got.sq_distance).sq_distance, got.sq_distance);
        }
    }
}
