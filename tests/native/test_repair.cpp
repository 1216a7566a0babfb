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

// A crumpled fold (a patch of a remesh where parts of a multi-part scan touch): three caps whose
// flips would duplicate edges, whose short edges may not collapse, and whose other collapses
// turn a neighbour's normal beyond the fold limit; the flips and collapses the repair can make
// undo each other round after round. The last rounds collapse whatever they turn.
TEST(Repair, DegenerateFacesInACrumpledFoldRemoved) {
    const double points[][3] = {
        {-0.013869085681005089, 0.0088057796456948445, -0.0091700036900947968},
        {-0.0070407949898498301, 0.012062313548495962, -0.0066628040311875747},
        {0.0020817403844349269, 0.011084516429368252, -0.0044925592125185654},
        {-0.0053260064942948215, 0.005509889509000887, -0.0066745253778248692},
        {-0.0094465225784919893, -0.0085313021334688655, -0.014091862635990271},
        {-0.0051984041945973281, 0.0054606609870826439, -0.0066372520757130848},
        {0.015037117073082362, -0.0032778212894861714, -0.0051555453418297148},
        {0.0011776467659894152, 0.0084915566476388982, -0.0045426471404825808},
        {-0.00081188770970913593, 0.0037683582352271427, -0.0053559275655198357},
        {-0.0035809849869768984, 0.0048366663012334721, -0.0061647954279103745},
        {0.0091601309369424566, -0.004315887997020762, -0.004127405903169068},
        {0.002209381557236878, 0.0026027630956299008, -0.0044733989401360974},
        {0.0034383263223554672, 0.0021286404940044079, -0.0041144177178735752},
        {0.0023502264914141424, 0.0025484256115433368, -0.0044322573949214794},
        {-0.0082354859509396472, -0.015273459331591632, 0.032993127706695602},
        {-0.00068206156582739652, 0.013675932331894347, -0.0052229064431221772},
        {0.0025701867075651474, 0.00096733172680407709, -0.0049628010986356719},
        {0.0054332433843845007, -0.020214521762058069, -0.013591018663563825},
        {0.018293086664688318, 0.003245432739038101, -0.0020545078871624378},
        {0.0061038573423395914, 0.0051339078515770797, -0.0033100935233353335},
        {-0.020687735818552044, -0.0084377298946375356, 0.031587018427048696},
        {0.013028702286379368, -0.0069467000954355207, -0.0093278754416011855},
        {-0.010273302683340091, -0.010730789208638791, 0.033805432268927404},
        {0.0055572176542474372, -0.0037604014838416022, -0.0055115750316305778},
        {-0.012907584941057426, -0.0079057052407339734, 0.033927790763905286},
        {0.011618994023581242, -0.00092785671732142916, -0.0022371886223515602},
        {-0.013869085681005089, 0.0088057796456948445, -0.0091700036900947968},
    };
    const int faces[][3] = {
        {3, 1, 0},    {1, 3, 2},    {6, 2, 3},    {4, 3, 0},    {3, 4, 5},    {26, 7, 8},   {8, 7, 10},
        {16, 8, 11},  {9, 15, 18},  {3, 5, 9},    {15, 9, 5},   {8, 13, 11},  {13, 8, 12},  {16, 11, 13},
        {8, 16, 26},  {4, 17, 5},   {26, 16, 19}, {16, 13, 19}, {21, 19, 13}, {15, 5, 20},  {20, 6, 3},
        {18, 20, 9},  {9, 20, 3},   {8, 23, 14},  {14, 22, 12}, {14, 21, 13}, {24, 14, 23}, {23, 8, 24},
        {13, 22, 14}, {13, 12, 22}, {12, 8, 14},  {18, 15, 20}, {10, 25, 8},  {5, 17, 20},  {24, 8, 25},
    };
    Points V(27, 3);
    for (int i = 0; i < 27; ++i) V.row(i) << points[i][0], points[i][1], points[i][2];
    Faces F(35, 3);
    for (int i = 0; i < 35; ++i) F.row(i) << faces[i][0], faces[i][1], faces[i][2];
    ASSERT_EQ(degenerate_faces(V, F).size(), 3u);
    SurfaceMesh m = SurfaceMesh::from_arrays(V, F);
    const DegenerateReport r = remove_degenerate_faces(m);
    EXPECT_EQ(r.left, 0);
    EXPECT_EQ(m.check_invariants(), "");
    EXPECT_TRUE(degenerate_faces(m.points(), m.faces()).empty());
    // Each collapse moves the surface by at most one edge of the caps (the longest is 4.7e-3).
    EXPECT_LT(hausdorff_distance(V, F, m.points(), m.faces()), 4.7e-3);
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
