// The error bound on coarse inputs, whose faces are much larger than the remesh's: the error
// control samples the input's long edges along their length, shrinks lengths below its usual
// floor where those are still too long for the bound, and phase 2 checks its moves against
// points along the input's edges, not its vertices only.
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "remeshing/error_bound.h"
#include "remeshing/segment_remeshing.h"
#include "spatial/aabb_tree.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lwr;

namespace {

// A fan of six uneven faces bent by 13 to 21 degrees between them: too gentle for creases at
// the default crease angle, so the remesh must follow the bends by its edge lengths.
MeshArrays bent_fan() {
    MeshArrays m;
    m.V.resize(7, 3);
    m.V << 14.0, 30.3, 2.9, 13.0, -0.3, 9.7, 22.1, -64.9, 13.7, -17.7, 29.5, -11.3, -16.2, 5.2, -3.7, -16.9, -25.1,
        -0.8, -26.0, 5.6, -4.2;
    m.F.resize(6, 3);
    m.F << 3, 4, 0, 1, 0, 4, 5, 2, 4, 1, 4, 2, 4, 3, 6, 4, 6, 5;
    return m;
}

}  // namespace

TEST(ErrorBoundCoarse, ABentFanOfSixFacesIsRemeshedWithinTheBound) {
    // Segment boundaries across the fan make the remesh refine it; between the few samples a
    // coarse input had (its vertices and edge midpoints) its bends were cut by 0.30-0.37 % of
    // the diagonal against the default bound of 0.2 %.
    const MeshArrays in = bent_fan();
    for (const std::vector<int>& labels : {std::vector<int>{0, 0, 0, 1, 1, 1}, std::vector<int>{0, 0, 1, 1, 0, 0}}) {
        SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
        mesh.set_labels(Eigen::Map<const Labels>(labels.data(), 6));
        RemeshOptions rar;
        rar.feature_angle_deg = kDefaultCreaseAngleDeg;
        segment_remesh(mesh, rar, SmallAngleOptions{});
        mesh.garbage_collection();
        const double percent = hausdorff_percent(in.V, in.F, mesh.points(), mesh.faces());
        EXPECT_LE(percent, 100 * kDefaultMaxErrorFraction) << "labels " << labels[2];
    }
}

TEST(ErrorBoundCoarse, ReferenceSamplesLieAlongCoarseBendsAtTheSpacing) {
    // Two triangles folded by 90 degrees along their shared edge 0-2 (length sqrt 2): a chord
    // over the mean edge length (1.08) cuts the fold by 0.38, beyond the bound 0.05, so the fold
    // gets points 2 * 0.05 apart and its midpoint; the borders are no bends. The vertices come
    // first, as given.
    Points V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0.5, 0.5, std::sqrt(0.5);
    Faces F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    const Points S = reference_samples(V, F, 0.05);
    EXPECT_EQ(S.topRows(4), V);
    ASSERT_EQ(S.rows(), 4 + 14 + 1);  // ceil(sqrt 2 / 0.1) = 15 pieces, and the midpoint
    for (Eigen::Index i = 4; i < S.rows(); ++i) {
        EXPECT_NEAR(S(i, 0), S(i, 1), 1e-12) << "sample " << i;
        EXPECT_NEAR(S(i, 2), 0, 1e-12) << "sample " << i;
        EXPECT_NEAR(S(i, 0), i < S.rows() - 1 ? (i - 3) / 15.0 : 0.5, 1e-12) << "sample " << i;
    }
    // A bound beyond the fold's cut, or none: the vertices. One that the cut exceeds by less
    // than kFeatureCutBounds still gets the points (a dense mesh's crease, cut between its
    // vertices by a remesh that rounds it).
    EXPECT_EQ(reference_samples(V, F, 0.4).rows(), 4);
    EXPECT_EQ(reference_samples(V, F, 0.2).rows(), 4 + 3);  // ceil(sqrt 2 / 0.4) = 4 pieces
    EXPECT_EQ(reference_samples(V, F, INFINITY).rows(), 4);
}

TEST(ErrorBoundCoarse, ReferenceSamplesHoldEachBendsMidpoint) {
    // The fold under bounds whose spacing divides it into an odd number of pieces (15 at 0.05,
    // 3 at 0.25): its midpoint, where a remesh that cuts the fold between two samples cuts it
    // deepest, is a sample all the same.
    Points V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0.5, 0.5, std::sqrt(0.5);
    Faces F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    for (const double bound : {0.05, 0.25}) {
        const Points S = reference_samples(V, F, bound);
        bool midpoint = false;
        for (Eigen::Index i = 4; i < S.rows(); ++i)
            midpoint |= (S.row(i) - Eigen::RowVector3d(0.5, 0.5, 0)).norm() < 1e-12;
        EXPECT_TRUE(midpoint) << "bound " << bound << ", " << S.rows() - 4 << " points";
    }
}

TEST(ErrorBoundCoarse, ReferenceSamplesScaleWithTheMeshNotTheBound) {
    // The same fold under a bound a million times finer than its edges: the points are spaced
    // wider, so that they number kReferenceSampleBudget, not sqrt 2 / 2e-9 (7e8, 17 GB).
    Points V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0.5, 0.5, std::sqrt(0.5);
    Faces F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    const Points S = reference_samples(V, F, 1e-9);
    EXPECT_LE(S.rows(), 4 + kReferenceSampleBudget + 1);
    EXPECT_GE(S.rows(), 4 + kReferenceSampleBudget - 1);
}

namespace {

// A valley: the square [0, 2]^2 folded down to depth 0.1 along x = 1.
MeshArrays valley() {
    MeshArrays m;
    m.V.resize(6, 3);
    m.V << 0, 0, 0, 0, 2, 0, 1, 0, -0.1, 1, 2, -0.1, 2, 0, 0, 2, 2, 0;
    m.F.resize(4, 3);
    m.F << 0, 2, 3, 0, 3, 1, 2, 4, 5, 2, 5, 3;
    return m;
}

double farthest_vertex(const Points& from, const AabbTree& to) {
    double d = 0;
    for (Eigen::Index i = 0; i < from.rows(); ++i)
        d = std::max(d, to.closest_point(from.row(i).transpose()).sq_distance);
    return std::sqrt(d);
}

}  // namespace

TEST(ErrorBoundCoarse, MissedPointsGetAVertexOnTheReference) {
    // The flat chord over the valley, corners on it: its bottom is 0.1 away, beyond the bound
    // 0.02, and the small-angle pass could only keep that distance (each sample may stay as far
    // as it starts). The repair reaches the bottom's vertices, and every vertex it adds lies on
    // the valley.
    const MeshArrays ref = valley();
    const AabbTree reference(ref.V, ref.F);
    Points V(4, 3);
    V << 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0;
    Faces F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    SurfaceMesh mesh = SurfaceMesh::from_arrays(V, F);
    const double max_error = 0.02;
    ASSERT_GT(farthest_vertex(ref.V, AabbTree(mesh.points(), mesh.faces())), 0.09);
    const int inserted = insert_missed_points(mesh, reference, ref.V, max_error);
    EXPECT_GT(inserted, 0);
    EXPECT_EQ(mesh.n_vertices(), 4 + inserted);
    EXPECT_EQ(mesh.check_invariants(), "");
    EXPECT_LE(farthest_vertex(ref.V, AabbTree(mesh.points(), mesh.faces())), max_error);
    for (int v = 4; v < mesh.vertices_size(); ++v)
        EXPECT_LT(reference.closest_point(mesh.position(v)).sq_distance, 1e-24) << "vertex " << v;
    // Within the bound already, or without one: nothing changes.
    SurfaceMesh same = SurfaceMesh::from_arrays(ref.V, ref.F);
    EXPECT_EQ(insert_missed_points(same, reference, ref.V, max_error), 0);
    EXPECT_EQ(insert_missed_points(mesh, reference, ref.V, INFINITY), 0);
}

namespace {

// The square [0, 4]^2 as a grid of 4 x 4 cells, two faces each; the centre vertex at depth \p dip.
MeshArrays dimpled_grid(double dip) {
    MeshArrays m;
    m.V.resize(25, 3);
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) m.V.row(5 * j + i) << i, j, i == 2 && j == 2 ? -dip : 0.0;
    m.F.resize(32, 3);
    for (int j = 0, f = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i, f += 2) {
            const int a = 5 * j + i;
            m.F.row(f) << a, a + 1, a + 6;
            m.F.row(f + 1) << a, a + 6, a + 5;
        }
    return m;
}

}  // namespace

TEST(ErrorBoundCoarse, ASlightMissShiftsTheNearestFaceInsteadOfAddingAVertex) {
    // The flat grid over a dimple 1.2 bounds deep: shifting the face nearest the dimple's bottom
    // towards it meets it, with the vertices and faces as they were (a split there leaves a
    // vertex of four faces next to two of seven, and here it could not even reach the bottom).
    const double max_error = 0.02;
    const MeshArrays ref = dimpled_grid(1.2 * max_error);
    const AabbTree reference(ref.V, ref.F);
    const MeshArrays flat = dimpled_grid(0);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(flat.V, flat.F);
    ASSERT_GT(farthest_vertex(ref.V, AabbTree(mesh.points(), mesh.faces())), max_error);
    EXPECT_EQ(insert_missed_points(mesh, reference, ref.V, max_error), 0);
    EXPECT_EQ(mesh.n_vertices(), 25);
    EXPECT_EQ(mesh.check_invariants(), "");
    EXPECT_LE(farthest_vertex(ref.V, AabbTree(mesh.points(), mesh.faces())), max_error);
    for (int v = 0; v < mesh.vertices_size(); ++v)  // the vertices stay within the bound too
        EXPECT_LE(reference.closest_point(mesh.position(v)).sq_distance, max_error * max_error) << "vertex " << v;
    // Beyond kRepairShiftBounds, a vertex is added at the bottom.
    const MeshArrays deep = dimpled_grid(3 * max_error);
    SurfaceMesh coarse = SurfaceMesh::from_arrays(flat.V, flat.F);
    EXPECT_GT(insert_missed_points(coarse, AabbTree(deep.V, deep.F), deep.V, max_error), 0);
    EXPECT_LE(farthest_vertex(deep.V, AabbTree(coarse.points(), coarse.faces())), max_error);
}

TEST(ErrorBoundCoarse, MissedFacePointsFindTheInsideOfAFaceATentPassesOver) {
    // One flat triangle of the reference, and a mesh over it raised to a tent: the same corners
    // and edges, with a vertex 0.5 above the centroid. Every point of reference_samples() (the
    // corners; the edges have no bend) lies on the mesh, but the face's middle is 0.5 below it,
    // beyond the bound 0.1.
    Points Vr(3, 3);
    Vr << 0, 0, 0, 10, 0, 0, 0, 10, 0;
    Faces Fr(1, 3);
    Fr << 0, 1, 2;
    Points V(4, 3);
    V << 0, 0, 0, 10, 0, 0, 0, 10, 0, 10.0 / 3, 10.0 / 3, 0.5;
    Faces F(3, 3);
    F << 0, 1, 3, 1, 2, 3, 2, 0, 3;
    const SurfaceMesh tent = SurfaceMesh::from_arrays(V, F);
    const double max_error = 0.1;
    const AabbTree over(tent.points(), tent.faces());
    const Points samples = reference_samples(Vr, Fr, max_error);
    for (Eigen::Index i = 0; i < samples.rows(); ++i)
        EXPECT_LE(over.closest_point(samples.row(i).transpose()).sq_distance, max_error * max_error);
    const Points missed = missed_face_points(tent, Vr, Fr, max_error);
    ASSERT_GT(missed.rows(), 0);
    for (Eigen::Index i = 0; i < missed.rows(); ++i) {
        const Vec3 p = missed.row(i).transpose();
        EXPECT_GT(over.closest_point(p).sq_distance, max_error * max_error) << "point " << i;
        EXPECT_NEAR(p.z(), 0, 1e-12);  // inside the reference's face
        EXPECT_GT(p.x(), 0);
        EXPECT_GT(p.y(), 0);
        EXPECT_LT(p.x() + p.y(), 10);
    }
    // The mesh on the reference, or no bound: none.
    EXPECT_EQ(missed_face_points(SurfaceMesh::from_arrays(Vr, Fr), Vr, Fr, max_error).rows(), 0);
    EXPECT_EQ(missed_face_points(tent, Vr, Fr, INFINITY).rows(), 0);
}

TEST(ErrorBoundCoarse, MissedFacePointsStayWithinTheirBudgetOnLongSlivers) {
    // A unit disk as a fan of 4000 slivers: each face is as long as the radius but has a 4000th
    // of the area, so a grid two bounds apart holds about 3800 points in each (15 million in
    // all) where the area alone asks for a few thousand. The mesh lies one unit above: every
    // point is missed, and the count stays within the budget.
    const int n = 4000;
    Points V(n + 1, 3);
    V.row(0) << 0, 0, 0;
    for (int i = 0; i < n; ++i) V.row(i + 1) << std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0;
    Faces F(n, 3);
    for (int i = 0; i < n; ++i) F.row(i) << 0, i + 1, (i + 1) % n + 1;
    Points above = V;
    above.col(2).array() += 1;
    const Points missed =
        missed_face_points(SurfaceMesh::from_arrays(above, F), V, F, 0.002 * bounding_box_diagonal(V));
    EXPECT_GT(missed.rows(), 0);
    EXPECT_LE(missed.rows(), kFaceSampleBudget);
}

TEST(ErrorBoundCoarse, PullTowardsReferenceBringsAPointNearTheBoundBackWithin) {
    // A flat 4 x 4 grid of unit squares, and the same grid as reference with its middle vertex
    // raised 0.95 bounds: within the bound, but beyond kPullFromBounds. The pull lifts the mesh
    // there to kPullToBounds of it; with every vertex locked it leaves the mesh as it is. (Without
    // the pull phase 2 leaves such a point between its samples as it is.)
    auto grid = [](double middle) {
        MeshArrays m = dimpled_grid(-middle);
        m.V.row(0) << -0.3, -0.2, 0;  // its corner's faces the worst: a shift may not make one worse
        return m;
    };
    const double max_error = 0.02;
    const MeshArrays flat = grid(0), raised = grid(0.95 * max_error);
    const AabbTree reference(raised.V, raised.F);
    const Vec3 apex = raised.V.row(12).transpose();
    auto apex_distance = [&](const SurfaceMesh& mesh) {
        return std::sqrt(AabbTree(mesh.points(), mesh.faces()).closest_point(apex).sq_distance);
    };
    SurfaceMesh mesh = SurfaceMesh::from_arrays(flat.V, flat.F);
    ASSERT_NEAR(apex_distance(mesh), 0.95 * max_error, 1e-12);
    EXPECT_GT(pull_towards_reference(mesh, reference, raised.V, raised.F, raised.V, max_error), 0);
    EXPECT_LE(apex_distance(mesh), (kPullToBounds + 1e-9) * max_error);
    EXPECT_LE(hausdorff_distance(mesh.points(), mesh.faces(), raised.V, raised.F), max_error);
    SurfaceMesh locked = SurfaceMesh::from_arrays(flat.V, flat.F);
    for (int v = 0; v < locked.vertices_size(); ++v) locked.set_locked(v, true);
    EXPECT_EQ(pull_towards_reference(locked, reference, raised.V, raised.F, raised.V, max_error), 0);
    EXPECT_EQ(locked.points(), flat.V);
    // A cancel asked for at the first report stops it before anything moves.
    SurfaceMesh cancelled = SurfaceMesh::from_arrays(flat.V, flat.F);
    int reports = 0;
    const Progress stop = [&](double) { return ++reports > 1; };
    EXPECT_THROW(pull_towards_reference(cancelled, reference, raised.V, raised.F, raised.V, max_error, stop),
                 Cancelled);
    EXPECT_EQ(reports, 1);
    EXPECT_EQ(cancelled.points(), flat.V);
}
