// The error bound where a uniform length is longer than the input's features: a hole narrower
// than the length must not be collapsed into faces across it, which the error control's samples
// on the input never see.
#include "measures/hausdorff.h"
#include "mesh/orientation.h"
#include "remeshing/remeshing.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

using namespace lwr;

namespace {

// A square plate 2 wide and \p t thick with a round hole of radius \p r through it, as a CAD
// exporter writes it: the hole's wall a ring of n long faces, each side of the plate a fan from
// the four corners to the hole's ring (n a multiple of 8). Its mean edge is longer than the hole.
MeshArrays plate_with_hole(int n, double r, double t) {
    const double pi = std::acos(-1.0);
    const int per = 4 + n;  // vertices per side: 4 corners, then the ring
    MeshArrays m;
    m.V.resize(2 * per, 3);
    for (int side = 0; side < 2; ++side) {
        const double z = side * t;
        for (int k = 0; k < 4; ++k)
            m.V.row(side * per + k) << std::sqrt(2.0) * std::cos(pi / 4 + k * pi / 2),
                std::sqrt(2.0) * std::sin(pi / 4 + k * pi / 2), z;
        for (int i = 0; i < n; ++i)
            m.V.row(side * per + 4 + i) << r * std::cos(2 * pi * i / n), r * std::sin(2 * pi * i / n), z;
    }
    auto corner = [&](int side, int k) { return side * per + ((k % 4) + 4) % 4; };
    auto ring = [&](int side, int i) { return side * per + 4 + ((i % n) + n) % n; };
    std::vector<std::array<int, 3>> faces;
    const int q = n / 8;
    for (int side = 0; side < 2; ++side)
        for (int k = 0; k < 4; ++k) {
            const int j0 = q * (2 * k - 1), j1 = q * (2 * k + 1), mid = (j0 + j1) / 2;
            faces.push_back({corner(side, k - 1), corner(side, k), ring(side, mid)});
            for (int i = j0; i < mid; ++i) faces.push_back({corner(side, k - 1), ring(side, i + 1), ring(side, i)});
            for (int i = mid; i < j1; ++i) faces.push_back({corner(side, k), ring(side, i + 1), ring(side, i)});
        }
    for (int i = 0; i < n; ++i) {
        faces.push_back({ring(0, i), ring(0, i + 1), ring(1, i + 1)});
        faces.push_back({ring(0, i), ring(1, i + 1), ring(1, i)});
    }
    for (int k = 0; k < 4; ++k) {
        faces.push_back({corner(0, k), corner(1, k + 1), corner(0, k + 1)});
        faces.push_back({corner(0, k), corner(1, k), corner(1, k + 1)});
    }
    m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t f = 0; f < faces.size(); ++f)
        m.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
    orient_faces(m.F, static_cast<int>(m.V.rows()));
    return m;
}

}  // namespace

TEST(ErrorBoundFeatures, AHoleNarrowerThanTheLengthKeepsItsWall) {
    // Uniform at the mean edge (0.54, nearly twice the hole's radius): the first iteration collapsed the
    // wall's ring into faces across the hole, 10.4 % of the diagonal off, and the error control,
    // measuring at the input's samples (all near the wall's faces), refined around them instead.
    // The field now starts at the length that cuts the wall's curvature by the error target.
    const MeshArrays in = plate_with_hole(40, 0.3, 0.15);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const RemeshReport report = remesh(mesh, RemeshOptions{});
    mesh.garbage_collection();
    EXPECT_GT(report.target_edge_length, 0.3);
    EXPECT_LT(hausdorff_percent(in.V, in.F, mesh.points(), mesh.faces()), 1.5);
}

TEST(ErrorBoundFeatures, ASheetsHoleNarrowerThanTheLengthKeepsItsOutline) {
    // One side of the plate alone, an open sheet (a CAD exporter's unstitched face): the hole is a
    // border loop, flat, so no bend of the surface marks it. At the mean edge the border's chords
    // cut across the hole and the faces covered it (5.3 % of the diagonal off): every input sample
    // lies in the remesh's plane, so the error control saw none of it. The border's turn caps the
    // field before the first iteration.
    const MeshArrays plate = plate_with_hole(40, 0.3, 0.15);
    const int per = 4 + 40, faces = 4 * (1 + 2 * 40 / 8);
    const MeshArrays in{plate.V.topRows(per), plate.F.topRows(faces)};
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const RemeshReport report = remesh(mesh, RemeshOptions{});
    mesh.garbage_collection();
    EXPECT_GT(report.target_edge_length, 0.3);
    EXPECT_LT(hausdorff_percent(in.V, in.F, mesh.points(), mesh.faces()), 0.3);
}
