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
