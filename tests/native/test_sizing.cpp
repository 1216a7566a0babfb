#include "mesh/primitives.h"
#include "remeshing/sizing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace lwr;

namespace {

// Largest |size(i) - size(j)| / |p_i - p_j| over the edges of F.
double max_slope(const Points& V, const Faces& F, const std::vector<double>& size) {
    double slope = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3);
            slope = std::max(slope, std::abs(size[a] - size[b]) / (V.row(a) - V.row(b)).norm());
        }
    return slope;
}

// Two triangles folded by 90 degrees along edge 0-2: a coarse bend at a cut of 0.2.
MeshArrays folded_pair() {
    Points V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0.5, 0.5, std::sqrt(0.5);
    Faces F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    return {V, F};
}

}  // namespace

TEST(Sizing, ShrinksWhereTheRemeshIsFarAndStaysGraded) {
    // Reference: a fine sphere. "Remesh": the fine sphere with a dent pushed in around +z, so
    // only the reference vertices near +z are far from it.
    const MeshArrays ref = icosphere(3);
    MeshArrays dented = ref;
    for (Eigen::Index v = 0; v < dented.V.rows(); ++v)
        if (dented.V(v, 2) > 0.9) dented.V.row(v) *= 0.9;
    const SurfaceMesh mesh = SurfaceMesh::from_arrays(dented.V, dented.F);
    const double base = 0.2, gradation = 0.25;
    SizingField field(ref.V, ref.F, std::vector<double>(ref.V.rows(), base), 1.0 / 8, 0.0, gradation);
    const ErrorSample e = field.cap_by_error(mesh, 0.01, false);
    EXPECT_GT(e.over_target, 0);
    EXPECT_NEAR(e.max_distance, 0.1, 1e-9);
    const std::vector<double>& s = field.sizes();
    for (Eigen::Index v = 0; v < ref.V.rows(); ++v) {
        if (ref.V(v, 2) > 0.95) {  // in the dent
            EXPECT_LT(s[v], base) << "vertex " << v;
        }
        if (ref.V(v, 2) < 0) {  // far from it
            EXPECT_EQ(s[v], base) << "vertex " << v;
        }
        EXPECT_GE(s[v], base / 8 * (1 - 1e-12));
    }
    EXPECT_LE(max_slope(ref.V, ref.F, s), gradation * (1 + 1e-9));

    // Steering to a vertex count scales the lengths, keeping the refined region smaller.
    const double before = field.expected_vertices();
    field.scale_to_vertices(2 * before);
    EXPECT_NEAR(field.expected_vertices(), 2 * before, 0.05 * before);
}

TEST(Sizing, RejectsBadBase) {
    const MeshArrays ref = icosphere(1);
    EXPECT_THROW(SizingField(ref.V, ref.F, std::vector<double>(3, 1.0), 0.125, 0.0, 0.25), std::invalid_argument);
    std::vector<double> base(ref.V.rows(), 1.0);
    base[5] = 0;
    EXPECT_THROW(SizingField(ref.V, ref.F, base, 0.125, 0.0, 0.25), std::invalid_argument);
}

namespace {

// A roof: a ridge 4 long from (0, 0, 0) to (4, 0, 0) between two slopes.
MeshArrays roof() {
    MeshArrays m;
    m.V.resize(6, 3);
    m.V << 0, 0, 0, 4, 0, 0, 0, -1, -0.5, 4, -1, -0.5, 0, 1, -0.5, 4, 1, -0.5;
    m.F.resize(4, 3);
    m.F << 0, 2, 3, 0, 3, 1, 0, 1, 5, 0, 5, 4;
    return m;
}

}  // namespace

// The roof with its ridge's ends and midpoint in place but dipped by 0.2 between them, at x = 1
// and x = 3: every vertex and edge midpoint of the roof lies on it.
SurfaceMesh dipped_roof() {
    Points V(9, 3);
    V << 0, 0, 0, 2, 0, 0, 4, 0, 0, 1, 0, -0.2, 3, 0, -0.2, 0, -1, -0.5, 4, -1, -0.5, 0, 1, -0.5, 4, 1, -0.5;
    Faces F(10, 3);
    // The ridge 0-3-1-4-2, fanned to the y = -1 side (5, 6) and the y = 1 side (7, 8).
    F << 0, 5, 3, 3, 5, 6, 3, 6, 1, 1, 6, 4, 4, 6, 2, 0, 3, 7, 3, 8, 7, 3, 1, 8, 1, 4, 8, 4, 2, 8;
    return SurfaceMesh::from_arrays(V, F);
}

// A field of one base length over \p ref: min_factor 1 / 8, no minimum size, gradation 0.25.
static SizingField uniform_field(const MeshArrays& ref, double base) {
    return SizingField(ref.V, ref.F, std::vector<double>(ref.V.rows(), base), 1.0 / 8, 0.0, 0.25);
}

TEST(Sizing, SamplesACoarseBendAlongItsLength) {
    // Only samples along the ridge see the dips, and only a coarse bend is sampled so.
    const MeshArrays ref = roof();
    const SurfaceMesh mesh = dipped_roof();
    const double base = 0.25, target = 0.01;
    SizingField plain = uniform_field(ref, base), coarse = uniform_field(ref, base);
    const ErrorSample p = plain.cap_by_error(mesh, target, false);
    const ErrorSample c = coarse.cap_by_error(mesh, target, false, 0.1);  // the ridge's cut: about 0.6
    EXPECT_GT(c.max_distance, p.max_distance + 0.03) << p.max_distance << " " << c.max_distance;
    EXPECT_LT(coarse.sizes()[0], plain.sizes()[0]);  // the ridge's ends shrink
    EXPECT_LT(coarse.sizes()[1], plain.sizes()[1]);
}

TEST(Sizing, ACoarseBendShrinksLinearlyAndBelowTheFloorOfALongBase) {
    // A cut bend's distance falls linearly with the length, not with its square: one call
    // shrinks its ends by target / distance (at most to a quarter), and repeated calls take a
    // long base below min_factor (1 / 8), down to a few targets or 1 / 32 of the base.
    const MeshArrays ref = roof();
    const SurfaceMesh mesh = dipped_roof();
    const double base = 2, target = 0.01;
    SizingField plain = uniform_field(ref, base), coarse = uniform_field(ref, base);
    for (int call = 0; call < 20; ++call) {
        plain.cap_by_error(mesh, target, false);
        coarse.cap_by_error(mesh, target, false, 0.1);
    }
    EXPECT_GE(plain.sizes()[0], base / 8 * (1 - 1e-12));
    EXPECT_LT(coarse.sizes()[0], base / 8);
    EXPECT_NEAR(coarse.sizes()[0], std::max(3 * target, base / 32), 1e-9);
}

TEST(Sizing, RemeshEdgesNearACoarseBendAreMeasuredAgainstTheReference) {
    // Reference: folded_pair().
    // "Remesh": the same two triangles and, apart, a triangle whose corners lie on the reference
    // but whose edge 1-3 passes 0.354 off it. Every reference sample lies on the first part (at
    // distance 0): only the remesh edge's midpoint sees the chord.
    const MeshArrays ref = folded_pair();
    const Points& V = ref.V;
    Points MV(7, 3);
    MV << V, V.row(1), V.row(3), V.row(2);
    Faces MF(3, 3);
    MF << 0, 1, 2, 0, 2, 3, 4, 6, 5;
    const SurfaceMesh mesh = SurfaceMesh::from_arrays(MV, MF);
    const double base = 0.5, chord = 0.5 / std::sqrt(2.0);
    SizingField coarse = uniform_field(ref, base), dense = uniform_field(ref, base);
    const ErrorSample c = coarse.cap_by_error(mesh, 0.05, false, 0.2);
    EXPECT_NEAR(c.max_distance, chord, 1e-9);
    EXPECT_GT(c.over_target, 0);
    // The bend's ends 0 and 2 shrink as at a cut bend, linearly (0.05 / 0.354, at most to a
    // quarter), not as a chord (by the square root, at most to a half).
    EXPECT_NEAR(coarse.sizes()[0], base / 4, 1e-12);
    EXPECT_NEAR(coarse.sizes()[2], base / 4, 1e-12);
    // Without coarse bends (a dense reference) the remesh's edges are not measured.
    const ErrorSample d = dense.cap_by_error(mesh, 0.05, false);
    EXPECT_EQ(d.max_distance, 0);
    EXPECT_EQ(dense.sizes()[0], base);
}

TEST(Sizing, RemeshEdgesBeyondAnOpenOutlineAreNoChords) {
    // The folded reference of the test above (a coarse bend at a cut of 0.2), and a "remesh" of
    // it with, apart, a triangle in face 0's plane whose corner (0.5, -0.5, 0) lies beyond the
    // reference's border y = 0: its edges' midpoints lie 0.25 off the outline, in the plane, a
    // notch shorter lengths do not take back. Only offsets off the plane count.
    const MeshArrays ref = folded_pair();
    const Points& V = ref.V;
    Points MV(7, 3);
    MV << V, 0, 0, 0, 1, 0, 0, 0.5, -0.5, 0;
    Faces MF(3, 3);
    MF << 0, 1, 2, 0, 2, 3, 4, 6, 5;
    const SurfaceMesh mesh = SurfaceMesh::from_arrays(MV, MF);
    const double base = 0.5;
    SizingField field = uniform_field(ref, base);
    const ErrorSample e = field.cap_by_error(mesh, 0.05, false, 0.2);
    EXPECT_LT(e.max_distance, 1e-12);
    EXPECT_EQ(e.over_target, 0);
    EXPECT_EQ(field.sizes()[0], base);
    EXPECT_EQ(field.sizes()[1], base);
}

TEST(Sizing, EdgeVerticesCountAFansSplitsTheFaceIntegralMisses) {
    // A fan of 32 unit spokes from a centre of size 0.01 to a rim of size 1 (no grading): splitting
    // each spoke down to the field adds the integral of 1 / size along it, ln(100) / 0.99, and the
    // spokes' sum is several times the face integral, which the thin faces keep small.
    const int k = 32;
    Points V(k + 1, 3);
    Faces F(k, 3);
    V.row(0) << 0, 0, 0;
    for (int i = 0; i < k; ++i) {
        const double a = 2 * M_PI * i / k;
        V.row(i + 1) << std::cos(a), std::sin(a), 0;
        F.row(i) << 0, i + 1, (i + 1) % k + 1;
    }
    std::vector<double> sizes(k + 1, 1.0);
    sizes[0] = 0.01;
    const SizingField field(V, F, sizes, 1.0 / 8, 0.0, 1e9);
    const double rim = 2 * std::sin(M_PI / k);  // rim edges: size 1 at both ends
    EXPECT_NEAR(field.integrated_edge_vertices(), k * (std::log(100.0) / 0.99 + rim), 1e-9);
    EXPECT_GT(field.integrated_edge_vertices(), 3 * field.integrated_vertices());
    // Equal sizes: length / size.
    const SizingField even(V, F, std::vector<double>(k + 1, 0.5), 1.0 / 8, 0.0, 1e9);
    EXPECT_NEAR(even.integrated_edge_vertices(), k * (1 + rim) / 0.5, 1e-9);
}

TEST(Sizing, CurvatureCapsTheFieldOnlyWhereItsChordsCutFarBeyondTheBound) {
    // An icosahedron taken as a unit sphere: curvature 1, so a chord of 0.5 cuts it by
    // 0.5^2 / 8 = 0.031; its edges are coarse bends (cut 0.19).
    const MeshArrays ref = icosphere(0);
    const double base = 0.5, target = 0.002;
    const std::vector<double> kappa(ref.V.rows(), 1.0);
    SizingField far = uniform_field(ref, base), near = uniform_field(ref, base), unknown = uniform_field(ref, base);
    far.cap_by_curvature(kappa, target, 0.01);
    near.cap_by_curvature(kappa, target, 0.05);
    unknown.cap_by_curvature(std::vector<double>(ref.V.rows(), -1.0), target, 0.01);
    for (Eigen::Index v = 0; v < ref.V.rows(); ++v) {
        EXPECT_NEAR(far.sizes()[v], std::sqrt(8 * target), 1e-12);  // its chord cuts by the target
        EXPECT_EQ(near.sizes()[v], base);
        EXPECT_EQ(unknown.sizes()[v], base);
    }
    // Never below min_factor (1 / 8) of the base.
    SizingField tight = uniform_field(ref, base);
    tight.cap_by_curvature(kappa, 1e-6, 0.01);
    EXPECT_NEAR(tight.sizes()[0], base / 8, 1e-12);
    // A dense reference (no coarse bend at that cut) keeps its field.
    const MeshArrays fine = icosphere(3);
    SizingField dense = uniform_field(fine, base);
    dense.cap_by_curvature(std::vector<double>(fine.V.rows(), 1.0), target, 0.01);
    EXPECT_EQ(dense.sizes()[0], base);
}

TEST(Sizing, ALinesTurnCapsTheFieldOnAnyReference) {
    // A dense reference (no coarse bend) whose vertex 0 is the turn of a line, curvature 1: a
    // chord of 0.5 cuts it by 0.031, beyond the target, so the field there starts at the length
    // whose chord cuts it by the target (cap_by_curvature() leaves a dense reference alone).
    const MeshArrays fine = icosphere(3);
    const double base = 0.5, target = 0.002;
    std::vector<double> kappa(fine.V.rows(), -1.0);
    kappa[0] = 1;
    SizingField lines = uniform_field(fine, base), surface = uniform_field(fine, base);
    lines.cap_lines_by_turn(kappa, target);
    surface.cap_by_curvature(kappa, target, 0.01);
    EXPECT_NEAR(lines.sizes()[0], std::sqrt(8 * target), 1e-12);
    EXPECT_EQ(surface.sizes()[0], base);
    EXPECT_GT(lines.sizes()[fine.V.rows() - 1], lines.sizes()[0]);  // graded away from it
    // A gentle turn (curvature 0.01: the chord cuts it by 0.0003) keeps the field.
    kappa[0] = 0.01;
    SizingField gentle = uniform_field(fine, base);
    gentle.cap_lines_by_turn(kappa, target);
    EXPECT_EQ(gentle.sizes()[0], base);
}

TEST(Sizing, IntegratedVerticesIntegrateTheFieldLinearInEachFace) {
    // One triangle with sizes 0.01, 0.1 and 0.2 at its corners (no grading between them): the
    // density 2 / (sqrt 3 s^2) summed over a fine subdivision, against the closed form.
    Points V(3, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
    Faces F(1, 3);
    F << 0, 1, 2;
    const std::vector<double> sizes = {0.01, 0.1, 0.2};
    const SizingField field(V, F, sizes, 1.0 / 8, 0.0, 1e9);
    const int n = 1000;
    double sum = 0;
    const double cell = 0.5 / (static_cast<double>(n) * n);  // area of each small triangle
    for (int i = 0; i < n; ++i)
        for (int j = 0; i + j < n; ++j)
            for (int up = 0; up < (i + j + 1 < n ? 2 : 1); ++up) {
                // centroid of the small triangle, in barycentric coordinates (u, w) of corners 1, 2
                const double u = (i + (up ? 2.0 : 1.0) / 3) / n, w = (j + (up ? 2.0 : 1.0) / 3) / n;
                const double s = (1 - u - w) * sizes[0] + u * sizes[1] + w * sizes[2];
                sum += cell * 2 / (std::sqrt(3.0) * s * s);
            }
    EXPECT_NEAR(field.integrated_vertices(), sum, 2e-3 * sum);
    EXPECT_GT(field.integrated_vertices(), 2 * field.expected_vertices());  // from the mean size, 0.103
    // Equal sizes: both are the equilateral count.
    const SizingField even(V, F, std::vector<double>(3, 0.1), 1.0 / 8, 0.0, 0.25);
    EXPECT_NEAR(even.integrated_vertices(), even.expected_vertices(), 1e-12 * even.expected_vertices());
}

TEST(Sizing, OnlyACoarseReferenceHasCoarseBends) {
    // The folded pair is coarse at a cut of 0.2 (see above), and no chord cuts it by half its edge;
    // a fine sphere has no such bend. The split cap counts the edge splits only where there are some.
    EXPECT_TRUE(uniform_field(folded_pair(), 0.5).has_coarse_bends(0.2));
    EXPECT_FALSE(uniform_field(folded_pair(), 0.5).has_coarse_bends(0.5));
    EXPECT_FALSE(uniform_field(icosphere(4), 0.05).has_coarse_bends(0.001));
}

TEST(Sizing, GradingGivesTheLeastPathSumExactly) {
    // Uneven base lengths and a few capped vertices; the graded field must be the fixpoint of
    // size(j) = min(own(j), size(i) + gradation |p_i - p_j|) over the edges, bit for bit (the
    // own lengths: the same field without grading, a gradation no edge can use).
    const MeshArrays m = icosphere(2);
    const int n = static_cast<int>(m.V.rows());
    std::vector<double> base(n), kappa(n, -1.0);
    for (int i = 0; i < n; ++i) base[i] = 0.05 + 0.3 * (0.5 + 0.5 * std::sin(7.0 * i));
    for (int i = 0; i < n; i += 17) kappa[i] = 50;
    const double gradation = 0.3;
    SizingField graded(m.V, m.F, base, 1.0 / 8, 0.01, gradation), own(m.V, m.F, base, 1.0 / 8, 0.01, 1e300);
    graded.cap_lines_by_turn(kappa, 0.001);
    own.cap_lines_by_turn(kappa, 0.001);
    std::vector<double> expected = own.sizes();
    for (bool changed = true; changed;) {
        changed = false;
        for (Eigen::Index f = 0; f < m.F.rows(); ++f)
            for (int k = 0; k < 3; ++k)
                for (const auto& [i, j] :
                     {std::pair(m.F(f, k), m.F(f, (k + 1) % 3)), {m.F(f, (k + 1) % 3), m.F(f, k)}}) {
                    const double candidate = expected[i] + gradation * (m.V.row(i) - m.V.row(j)).norm();
                    if (candidate < expected[j]) expected[j] = candidate, changed = true;
                }
    }
    EXPECT_NE(expected, own.sizes());  // the grading did something
    EXPECT_EQ(graded.sizes(), expected);
}
