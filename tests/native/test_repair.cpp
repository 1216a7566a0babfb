// split_nonmanifold_vertices: each fan around a vertex gets its own vertex, so that what
// from_arrays refused as a non-manifold vertex becomes a valid mesh with the same faces.
// remove_degenerate_faces: caps flipped and needles collapsed, the surface and locked vertices
// as they were.
#include "measures/hausdorff.h"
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

// A flat grid with one vertex moved onto the middle of the opposite edge of one of its faces (a
// cap) and another moved next to a neighbour (a needle: two corners coincide).
MeshArrays grid_with_degenerate_faces() {
    MeshArrays m = grid(6, 6);
    const SurfaceMesh s = SurfaceMesh::from_arrays(m.V, m.F);
    const int cap = 2 * 7 + 2, needle = 4 * 7 + 4;
    const int h = s.halfedge_of_vertex(cap);
    const int a = s.to_vertex(h), b = s.to_vertex(s.next(h));
    m.V.row(cap) = 0.5 * (m.V.row(a) + m.V.row(b));
    m.V.row(needle) = m.V.row(s.to_vertex(s.halfedge_of_vertex(needle))) + Eigen::RowVector3d(1e-9, 0, 0);
    return m;
}

TEST(Repair, DegenerateFacesRemovedSurfaceKept) {
    const MeshArrays in = grid_with_degenerate_faces();
    const std::vector<int> before = degenerate_faces(in.V, in.F);
    ASSERT_GE(before.size(), 2u);
    SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
    m.set_locked(0, true);
    const Vec3 locked = m.position(0);
    const DegenerateReport r = remove_degenerate_faces(m);
    EXPECT_EQ(r.left, 0);
    EXPECT_GE(r.removed, 2);
    EXPECT_EQ(m.check_invariants(), "");
    EXPECT_TRUE(degenerate_faces(m.points(), m.faces()).empty());
    EXPECT_TRUE(m.position(0) == locked);
    EXPECT_LT(hausdorff_distance(in.V, in.F, m.points(), m.faces()), 1e-8);
}

// Phase 1's slivers folded into a fin (a patch of couplingdown's remesh): corners 0 and 2
// coincide but share three neighbours, 1, 3 and 6, so their edge may not collapse, and every
// other flip or collapse duplicated an edge or folded a face. Vertex 1, of valence 3, is the
// fin's tip: its three faces become one, and then 0 and 2 collapse.
TEST(Repair, DegenerateFacesInAFinOfSliversRemoved) {
    Points V(9, 3);
    V << 0.22012599999999999, 2.3976615904474308e-10, 0.10901729162769473,  //
        0.20912, 8.6477999999999999e-10, 0.10901729497827424,               //
        0.22012599999999999, 2.3976615812960882e-10, 0.10901729330298446,   //
        0.20905112914606652, -0.0013141757174629325, 0.1085266882423607,    //
        0.20912, 8.6477999999999999e-10, 0.10905524205460793,               //
        0.22012599999999999, 2.3975924561061558e-10, 0.10902994769988054,   //
        0.20912, 8.6477999999999999e-10, 0.10905524079814066,               //
        0.22012599999999999, 2.3975067070525213e-10, 0.10904564712463208,   //
        0.20912, 8.6477999999999999e-10, 0.10905492165544936;
    Faces F(10, 3);
    F << 0, 1, 2, 2, 1, 3, 1, 0, 3, 4, 5, 2, 6, 3, 0, 2, 6, 0, 3, 4, 2, 7, 2, 8, 6, 2, 7, 5, 8, 2;
    ASSERT_EQ(degenerate_faces(V, F).size(), 2u);
    SurfaceMesh m = SurfaceMesh::from_arrays(V, F);
    const DegenerateReport r = remove_degenerate_faces(m);
    EXPECT_EQ(r.left, 0);
    EXPECT_EQ(m.check_invariants(), "");
    EXPECT_TRUE(degenerate_faces(m.points(), m.faces()).empty());
    EXPECT_GT(m.n_faces(), 0);
}

TEST(Repair, MeshWithoutDegenerateFacesUnchanged) {
    const MeshArrays in = icosphere(2);
    EXPECT_TRUE(degenerate_faces(in.V, in.F).empty());
    SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
    const DegenerateReport r = remove_degenerate_faces(m);
    EXPECT_EQ(r.removed, 0);
    EXPECT_TRUE(m.points() == in.V);
    EXPECT_TRUE(m.faces() == in.F);
}

}  // namespace
}  // namespace lwr
