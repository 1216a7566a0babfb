// split_nonmanifold_vertices: each fan around a vertex gets its own vertex, so that what
// from_arrays refused as a non-manifold vertex becomes a valid mesh with the same faces.
#include "mesh/primitives.h"
#include "mesh/repair.h"
#include "mesh/surface_mesh.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lwr {
namespace {

// Two copies of a mesh, the second moved so that its vertex `tip` lands on the first's and
// then merged into it: the parts touch at one vertex only.
MeshArrays touching_at_a_vertex(const MeshArrays& part, int tip) {
    const long n = part.V.rows();
    MeshArrays m;
    m.V.resize(2 * n, 3);
    m.V.topRows(n) = part.V;
    m.V.bottomRows(n) = part.V;
    const Eigen::RowVector3d shift = 2 * part.V.row(tip);
    for (long i = n; i < 2 * n; ++i) m.V.row(i) = shift - m.V.row(i);
    m.F.resize(2 * part.F.rows(), 3);
    m.F.topRows(part.F.rows()) = part.F;
    for (long f = 0; f < part.F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int v = part.F(f, k);
            m.F(part.F.rows() + f, k) = v == tip ? tip : v + static_cast<int>(n);
        }
    return m;
}

TEST(Repair, TwoSpheresTouchingAtAVertexGetOneVertexEach) {
    MeshArrays m = touching_at_a_vertex(icosphere(1), 0);
    EXPECT_THROW(SurfaceMesh::from_arrays(m.V, m.F), std::invalid_argument);
    const Faces before = m.F;
    const long n = m.V.rows();
    EXPECT_EQ(split_nonmanifold_vertices(m.V, m.F), 1);
    ASSERT_EQ(m.V.rows(), n + 1);
    EXPECT_TRUE(m.V.row(n) == m.V.row(0));
    const SurfaceMesh mesh = SurfaceMesh::from_arrays(m.V, m.F);
    EXPECT_EQ(mesh.check_invariants(), "");
    // Only the second sphere's corners at the tip moved to the copy.
    for (long f = 0; f < m.F.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            if (before(f, k) != m.F(f, k)) {
                EXPECT_TRUE(before(f, k) == 0 && m.F(f, k) == n);
            }
}

TEST(Repair, GridsTouchingAtACornerAndManifoldMeshesUnchanged) {
    // Two squares sharing a corner vertex: two border fans meet there.
    MeshArrays m = touching_at_a_vertex(grid(3, 3), 0);
    EXPECT_THROW(SurfaceMesh::from_arrays(m.V, m.F), std::invalid_argument);
    EXPECT_EQ(split_nonmanifold_vertices(m.V, m.F), 1);
    EXPECT_EQ(SurfaceMesh::from_arrays(m.V, m.F).check_invariants(), "");
    // A manifold mesh, closed or with a border, is left as it is.
    for (MeshArrays a : {icosphere(2), grid(4, 5), cylinder(1, 2, 12, 3)}) {
        const MeshArrays copy = a;
        EXPECT_EQ(split_nonmanifold_vertices(a.V, a.F), 0);
        EXPECT_TRUE(a.V == copy.V && a.F == copy.F);
    }
}

TEST(Repair, EdgeOfThreeFacesLeftForTheCheckToName) {
    MeshArrays fin;
    fin.V.resize(5, 3);
    fin.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
    fin.F.resize(3, 3);
    fin.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    const Faces before = fin.F;
    EXPECT_EQ(split_nonmanifold_vertices(fin.V, fin.F), 0);
    EXPECT_TRUE(fin.F == before);
    EXPECT_THROW(SurfaceMesh::from_arrays(fin.V, fin.F), std::invalid_argument);
}

TEST(Repair, RejectsIndicesOutOfRange) {
    MeshArrays a = grid(2, 2);
    a.F(1, 2) = static_cast<int>(a.V.rows());
    EXPECT_THROW(split_nonmanifold_vertices(a.V, a.F), std::invalid_argument);
    a.F(1, 2) = -1;
    EXPECT_THROW(split_nonmanifold_vertices(a.V, a.F), std::invalid_argument);
}

}  // namespace
}  // namespace lwr
