// The whole remesh (segment_remesh, both phases, the pipeline's defaults) keeps the input's
// corners, its border turns over kCornerTurnDeg and its creases: on coarse polyhedra a corner
// moved by phase 2 costs more than the error bound.
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "mesh/creases.h"
#include "mesh/orientation.h"
#include "mesh/primitives.h"
#include "remeshing/segment_remeshing.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

using namespace lwr;

namespace {

SegmentRemeshReport run_pipeline(SurfaceMesh& mesh) {
    RemeshOptions rar;
    rar.feature_angle_deg = kDefaultCreaseAngleDeg;
    return segment_remesh(mesh, rar, SmallAngleOptions{});
}

//! The distance from p to the nearest vertex of m.
double nearest_vertex(const SurfaceMesh& m, const Vec3& p) {
    double best = INFINITY;
    for (int v = 0; v < m.vertices_size(); ++v)
        if (!m.is_deleted_vertex(v)) best = std::min(best, (m.position(v) - p).norm());
    return best;
}

//! Every listed input vertex is a vertex of the result, where it was; with \p bound the result is
//! within the default bound of the input.
SegmentRemeshReport expect_kept(const MeshArrays& in, const std::vector<int>& vertices, bool bound = true) {
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const SegmentRemeshReport r = run_pipeline(mesh);
    EXPECT_EQ(mesh.check_invariants(), "");
    mesh.garbage_collection();
    const double diagonal = bounding_box_diagonal(in.V);
    for (int v : vertices) EXPECT_LT(nearest_vertex(mesh, in.V.row(v).transpose()), 1e-9 * diagonal) << "vertex " << v;
    if (bound) {
        EXPECT_LE(hausdorff_percent(in.V, in.F, mesh.points(), mesh.faces()), 100 * kDefaultMaxErrorFraction * 1.05);
    }
    EXPECT_GT(r.kept_corners, 0);
    return r;
}

//! The border vertices of \p in where the border turns by more than kCornerTurnDeg.
std::vector<int> border_turns(const MeshArrays& in) {
    const SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
    std::vector<int> out;
    for (int v = 0; v < m.vertices_size(); ++v) {
        if (!m.is_border_vertex(v)) continue;
        std::vector<int> ends;
        m.for_each_outgoing(v, [&](int h) {
            if (m.is_border_edge(SurfaceMesh::edge(h))) ends.push_back(m.to_vertex(h));
        });
        const Vec3 a = m.position(v) - m.position(ends[0]), b = m.position(ends[1]) - m.position(v);
        if (std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI > kCornerTurnDeg) out.push_back(v);
    }
    return out;
}

}  // namespace

TEST(FeaturesKept, BoxKeepsItsCorners) {
    const MeshArrays in = box(1);  // 8 corners, 12 creases of 90 degrees
    std::vector<int> all;
    for (int v = 0; v < in.V.rows(); ++v) all.push_back(v);
    expect_kept(in, all);
}

TEST(FeaturesKept, PyramidKeepsItsApexAndBase) {
    // A long square pyramid (CGAL's pyramid.off): edges bent by 87 to 95 degrees, meeting at the
    // apex at 27.3 degrees. The corners stay; the edges to the apex are free (kept, they would
    // pin triangles of 27.3 degrees), so the bound is not promised here.
    MeshArrays in;
    in.V.resize(5, 3);
    in.V << -1, -0.5, -0.5, -1, -0.5, 0.5, -1, 0.5, 0.5, -1, 0.5, -0.5, 1, 0, 0;
    in.F.resize(6, 3);
    in.F << 1, 0, 4, 2, 1, 4, 3, 2, 4, 0, 3, 4, 0, 1, 2, 0, 2, 3;
    expect_kept(in, {0, 1, 2, 3, 4}, false);
    const ScaleFeatures f =
        scale_features(SurfaceMesh::from_arrays(in.V, in.F), 0.002 * bounding_box_diagonal(in.V), kDefaultMinAngleDeg);
    EXPECT_EQ(f.creases.size(), 4u);  // the base's
    EXPECT_EQ(f.corners, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(FeaturesKept, SharpBorderCornerIsLeftAndSaid) {
    // A flat triangle with a corner of 20 degrees: its corners are kept, so its triangles there
    // keep an angle of 20 degrees; they are the only bad faces left, and the report counts them.
    MeshArrays in;
    in.V.resize(3, 3);
    const double t = std::tan(10 * M_PI / 180);
    in.V << 0, 0, 0, 1, -t, 0, 1, t, 0;
    in.F.resize(1, 3);
    in.F << 0, 1, 2;
    const SegmentRemeshReport r = expect_kept(in, {0, 1, 2});
    EXPECT_GE(r.angles.pinned_after, 1);
    EXPECT_EQ(r.angles.bad_after, r.angles.pinned_after);
}

TEST(FeaturesKept, SharpBorderTipKeepsOneFaceOfItsOwnSize) {
    // A flat sheet ending in a tip of 8 degrees (one face there, as at the tip of CGAL's lion):
    // the tip stays with its angle, in one face of the remesh's size. A split of a border edge
    // at the tip makes a copy of the tip's face half as long, with the same angle; repeated pass
    // after pass, they made a fan of faces down to 1e-9 of the length and less.
    MeshArrays in;
    in.V.resize(5, 3);
    const double t = std::tan(4 * M_PI / 180);
    in.V << 0, 0, 0, 1, -t, 0, 1, t, 0, 1.5, -0.5, 0, 1.5, 0.5, 0;
    in.F.resize(3, 3);
    in.F << 0, 1, 2, 1, 3, 4, 1, 4, 2;
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const SegmentRemeshReport r = run_pipeline(mesh);
    EXPECT_EQ(mesh.check_invariants(), "");
    mesh.garbage_collection();
    const Vec3 tip = in.V.row(0).transpose();
    int at_tip = -1;
    double shortest = INFINITY;
    for (int e = 0; e < mesh.edges_size(); ++e) shortest = std::min(shortest, mesh.edge_length(e));
    for (int v = 0; v < mesh.vertices_size(); ++v)
        if ((mesh.position(v) - tip).norm() < 1e-12) at_tip = v;
    ASSERT_GE(at_tip, 0) << "the tip is kept";
    EXPECT_EQ(mesh.valence(at_tip), 2) << "one face at the tip";
    EXPECT_GT(shortest, 0.01 * r.remesh.target_edge_length) << "no micro edge";
    const QualityReport q = quality(mesh.points(), mesh.faces());
    EXPECT_NEAR(q.angle_min, 8.0, 1e-6) << "the tip's own angle";
    EXPECT_EQ(r.angles.pinned_after, 1);
    EXPECT_EQ(r.angles.bad_after, 1);
}

TEST(FeaturesKept, ManySharpBorderCornersLeaveNoOtherBadFace) {
    // A flat star of 60 spikes with tips of 20 degrees between straight sides: 60 kept corners
    // whose faces stay at 20 degrees, which no operation lifts. The other bad faces, between the
    // spikes, still get the attempts they need.
    constexpr int n = 60;
    const double a = M_PI / n, tip = 20 * M_PI / 180;
    const double R = std::cos(a) + std::sin(a) / std::tan(tip / 2);
    MeshArrays in;
    in.V.resize(2 * n + 1, 3);
    in.F.resize(2 * n, 3);
    in.V.row(0) << 0, 0, 0;
    for (int i = 0; i < n; ++i) {
        in.V.row(1 + i) << std::cos(2 * a * i), std::sin(2 * a * i), 0;
        in.V.row(1 + n + i) << R * std::cos(2 * a * i + a), R * std::sin(2 * a * i + a), 0;
        const int next = 1 + (i + 1) % n;
        in.F.row(2 * i) << 0, 1 + i, next;
        in.F.row(2 * i + 1) << 1 + i, 1 + n + i, next;
    }
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const SegmentRemeshReport r = run_pipeline(mesh);
    EXPECT_EQ(mesh.check_invariants(), "");
    EXPECT_EQ(r.angles.pinned_after, n);
    EXPECT_EQ(r.angles.bad_after, r.angles.pinned_after);
    EXPECT_GE(r.angles.min_angle_after, 20 - 1e-6);
}

TEST(FeaturesKept, LShapedSheetKeepsItsBorderTurns) {
    // An L of three unit squares, folded by 40 degrees along x = 1, and a border vertex (8) where
    // the border turns by 7 degrees only.
    MeshArrays in;
    in.V.resize(9, 3);
    const double c = std::cos(40 * M_PI / 180), s = std::sin(40 * M_PI / 180);
    in.V << 0, 0, 0, 1, 0, 0, 1 + c, 0, s, 1 + c, 1, s, 1, 1, 0, 1, 2, 0, 0, 2, 0, 0, 1, 0, 1 + 0.5 * c, -0.03, 0.5 * s;
    in.F.resize(7, 3);
    in.F << 0, 1, 4, 0, 4, 7, 7, 4, 5, 7, 5, 6, 1, 8, 4, 8, 2, 3, 8, 3, 4;
    const std::vector<int> turns = border_turns(in);
    ASSERT_EQ(turns, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));  // not 7 (straight) nor 8 (7 degrees)
    expect_kept(in, turns);
}

TEST(ScaleFeatures, FindsABoxsCreasesAndCornersButNothingOnASphere) {
    const SurfaceMesh cube = SurfaceMesh::from_arrays(box(1).V, box(1).F);
    const ScaleFeatures f = scale_features(cube, 0.002 * bounding_box_diagonal(cube.points()));
    EXPECT_EQ(f.creases.size(), 12u);
    EXPECT_EQ(f.corners.size(), 8u);
    const MeshArrays ball = icosphere(3);
    const SurfaceMesh sphere = SurfaceMesh::from_arrays(ball.V, ball.F);
    const ScaleFeatures g = scale_features(sphere, 0.002 * bounding_box_diagonal(ball.V));
    EXPECT_TRUE(g.creases.empty());
    EXPECT_TRUE(g.corners.empty());
}

TEST(ScaleFeatures, AGentleBendIsACreaseOnlyWhereItsChordCutsBeyondTheBound) {
    // Two unit squares meeting at 20 degrees: the cut at a unit scale is 0.5 sin(10 deg) = 0.087.
    MeshArrays in;
    in.V.resize(6, 3);
    const double c = std::cos(20 * M_PI / 180), s = std::sin(20 * M_PI / 180);
    in.V << 0, 0, 0, 1, 0, 0, 1 + c, 0, s, 0, 1, 0, 1, 1, 0, 1 + c, 1, s;
    in.F.resize(4, 3);
    in.F << 0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4;
    const SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
    EXPECT_EQ(scale_features(m, 0.087 / kFeatureCutBounds * 0.9).creases.size(), 1u);
    EXPECT_TRUE(scale_features(m, 0.087 / kFeatureCutBounds * 1.1).creases.empty());
}

TEST(FeaturesKept, NoCreasesWhenNoneAreAskedFor) {
    // Crease angle 0 keeps no creases: the box's corners and edges may move (within the bound).
    const MeshArrays in = box(1);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions rar;
    rar.feature_angle_deg = 0;
    const SegmentRemeshReport r = segment_remesh(mesh, rar, SmallAngleOptions{});
    EXPECT_EQ(r.kept_creases, 0);
    EXPECT_EQ(r.kept_corners, 0);
}

//! A unit box whose side x = 0 has a step of height \p d at z = 0.5 (the lower half at x = 0, the
//! upper at x = d): an imprecise polyhedron's jog, with two needles on each of its short edges.
MeshArrays box_with_step(double d) {
    std::vector<Vec3> points;
    auto v = [&](double x, double y, double z) {
        const Vec3 p(x, y, z);
        for (size_t i = 0; i < points.size(); ++i)
            if (points[i] == p) return static_cast<int>(i);
        points.push_back(p);
        return static_cast<int>(points.size()) - 1;
    };
    std::vector<std::array<int, 3>> tris;
    const double quads[6][4][3] = {
        {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}},     {{d, 0, 1}, {1, 0, 1}, {1, 1, 1}, {d, 1, 1}},
        {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},     {{0, 0, 0}, {0, 0, .5}, {0, 1, .5}, {0, 1, 0}},
        {{0, 0, .5}, {d, 0, .5}, {d, 1, .5}, {0, 1, .5}}, {{d, 0, .5}, {d, 0, 1}, {d, 1, 1}, {d, 1, .5}}};
    for (const auto& q : quads) {
        int c[4];
        for (int k = 0; k < 4; ++k) c[k] = v(q[k][0], q[k][1], q[k][2]);
        tris.push_back({c[0], c[1], c[2]});
        tris.push_back({c[0], c[2], c[3]});
    }
    for (double y : {0.0, 1.0}) {  // the sides y = 0 and y = 1, each an L-shaped hexagon
        const double xz[6][2] = {{0, 0}, {1, 0}, {1, 1}, {d, 1}, {d, .5}, {0, .5}};
        int c[6];
        for (int k = 0; k < 6; ++k) c[k] = v(xz[k][0], y, xz[k][1]);
        for (const auto& t :
             {std::array<int, 3>{c[1], c[2], c[3]}, {c[1], c[3], c[4]}, {c[0], c[1], c[4]}, {c[0], c[4], c[5]}})
            tris.push_back(y == 0 ? t : std::array<int, 3>{t[0], t[2], t[1]});
    }
    MeshArrays out;
    out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
    for (size_t i = 0; i < points.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
    out.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
    for (size_t i = 0; i < tris.size(); ++i)
        out.F.row(static_cast<Eigen::Index>(i)) << tris[i][0], tris[i][1], tris[i][2];
    orient_faces(out.F, static_cast<int>(out.V.rows()));
    return out;
}

TEST(FeaturesKept, AStepBelowTheBoundIsWeldedAndItsNeedlesGo) {
    // The step's corners, a millimetre apart on a metre box (the bound is 3.5 mm), would be kept
    // corners joined by kept creases: each of them pins a needle no repair can lift.
    for (double d : {1e-4, 1e-3, 3e-3}) {
        const MeshArrays in = box_with_step(d);
        SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
        const SegmentRemeshReport r = run_pipeline(mesh);
        EXPECT_EQ(mesh.check_invariants(), "");
        mesh.garbage_collection();
        EXPECT_GT(r.welded, 0) << "step " << d;
        EXPECT_GE(quality(mesh.points(), mesh.faces()).angle_min, kDefaultMinAngleDeg) << "step " << d;
        EXPECT_LE(hausdorff_percent(in.V, in.F, mesh.points(), mesh.faces()), 100 * kDefaultMaxErrorFraction) << d;
    }
}

TEST(FeaturesKept, AStepBeyondTheBoundStays) {
    // A step of 1 cm on the metre box is the shape's: no weld, and the result keeps it.
    const MeshArrays in = box_with_step(0.01);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const SegmentRemeshReport r = run_pipeline(mesh);
    mesh.garbage_collection();
    EXPECT_EQ(r.welded, 0);
    EXPECT_LE(hausdorff_percent(in.V, in.F, mesh.points(), mesh.faces()), 100 * kDefaultMaxErrorFraction);
}

// A segmentation may move vertices off the input (refine: up to half the bound). Phase 2 then
// keeps its bound against the reference given (the input), not against the mesh it got.
TEST(SegmentRemesh, KeepsTheBoundAgainstTheReference) {
    const MeshArrays in = icosphere(4);
    const double bound = kDefaultMaxErrorFraction * bounding_box_diagonal(in.V);
    Points moved = in.V;
    for (Eigen::Index v = 0; v < moved.rows(); ++v)
        if (std::abs(moved(v, 2)) < 0.2) moved.row(v) *= 1 - 0.5 * bound;  // unit sphere: radial
    Labels labels(in.F.rows());
    for (Eigen::Index f = 0; f < in.F.rows(); ++f)
        labels(f) = in.V(in.F(f, 0), 2) + in.V(in.F(f, 1), 2) + in.V(in.F(f, 2), 2) > 0 ? 1 : 0;
    RemeshOptions rar;
    rar.mode = RemeshOptions::Mode::Adaptive;
    rar.feature_angle_deg = kDefaultCreaseAngleDeg;
    auto run = [&](const MeshArrays* reference) {
        SurfaceMesh mesh = SurfaceMesh::from_arrays(moved, in.F);
        mesh.set_labels(labels);
        segment_remesh(mesh, rar, SmallAngleOptions{}, reference);
        mesh.garbage_collection();
        return hausdorff_percent(in.V, in.F, mesh.points(), mesh.faces());
    };
    EXPECT_GT(run(nullptr), 100 * kDefaultMaxErrorFraction);  // the shift and the bound stack up
    EXPECT_LE(run(&in), 100 * kDefaultMaxErrorFraction);
}

TEST(SegmentRemesh, RefusesABadReference) {
    const MeshArrays in = icosphere(2);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    MeshArrays empty{in.V, Faces(0, 3)};
    EXPECT_THROW(segment_remesh(mesh, RemeshOptions{}, SmallAngleOptions{}, &empty), std::invalid_argument);
    MeshArrays out_of_range = in;
    out_of_range.F(0, 0) = static_cast<int>(in.V.rows());
    EXPECT_THROW(segment_remesh(mesh, RemeshOptions{}, SmallAngleOptions{}, &out_of_range), std::invalid_argument);
}
