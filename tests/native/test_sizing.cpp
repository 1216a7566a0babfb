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
