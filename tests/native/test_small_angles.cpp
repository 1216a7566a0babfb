#include "io/mesh_io.h"
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "mesh/primitives.h"
#include "remeshing/segment_remeshing.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <string>

using namespace lwr;

namespace {

struct Case {
    const char* name;
    double min_angle;
};

class SmallAngles : public ::testing::TestWithParam<Case> {};

std::string mesh_path(const char* name) { return std::string(LWR_MESH_DIR) + "/" + name + ".off"; }

}  // namespace

TEST_P(SmallAngles, SharedMeshReachesThresholdWithinHausdorffBound) {
    const Case c = GetParam();
    const std::string path = mesh_path(c.name);
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
    const MeshArrays in = read_mesh(path);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const AabbTree reference(in.V, in.F);
    SmallAngleOptions options;
    options.min_angle_deg = c.min_angle;
    const SmallAngleReport r = remove_small_angles(mesh, reference, options);

    EXPECT_EQ(mesh.check_invariants(), "");
    const Points V = mesh.points();
    const Faces F = mesh.faces();
    const Eigen::VectorXd angles = face_min_angles(V, F);
    const int bad = static_cast<int>((angles.array() < c.min_angle).count());
    EXPECT_EQ(bad, r.bad_after) << "the report must agree with an independent count";
    EXPECT_EQ(r.bad_after, 0) << c.name << ": " << r.bad_after << " triangles below " << c.min_angle;
    EXPECT_NEAR(r.min_angle_after, angles.minCoeff(), 1e-9);
    for (int f = 0; f < F.rows(); ++f)
        if (angles[f] < c.min_angle) {
            const auto t = mesh.face_vertices(f);
            auto ang = triangle_angles(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]));
            std::printf("  bad face %d: angles %.1f %.1f %.1f border %d %d %d valence %d %d %d\n", f, ang[0], ang[1],
                        ang[2], mesh.is_border_vertex(t[0]), mesh.is_border_vertex(t[1]), mesh.is_border_vertex(t[2]),
                        mesh.valence(t[0]), mesh.valence(t[1]), mesh.valence(t[2]));
        }
    const double h = hausdorff_percent(in.V, in.F, V, F);
    EXPECT_LE(h, 0.3);
    const QualityReport q0 = quality(in.V, in.F), q1 = quality(V, F);
    std::printf(
        "[%s %.0f] bad %d -> %d, min angle %.2f -> %.2f, Q_avg %.4f -> %.4f, #v %d -> %d, "
        "hausdorff %.3f%%, collapses %d flips %d splits %d relocations %d passes %d, %.2f s\n",
        c.name, c.min_angle, r.bad_before, r.bad_after, r.min_angle_before, r.min_angle_after, q0.q_avg, q1.q_avg,
        q0.vertices, q1.vertices, h, r.collapses, r.flips, r.splits, r.relocations, r.passes, r.seconds);
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, SmallAngles,
                         ::testing::Values(Case{"lion-head", 30}, Case{"fandisk", 30}, Case{"elephant", 30},
                                           Case{"camel", 30}, Case{"mannequin-devil", 30}, Case{"knot1", 30},
                                           Case{"lion-head", 35}, Case{"fandisk", 35}, Case{"elephant", 35},
                                           Case{"camel", 35}, Case{"mannequin-devil", 35}, Case{"knot1", 35}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             std::string n =
                                 std::string(info.param.name) + "_" + std::to_string(int(info.param.min_angle));
                             for (char& ch : n)
                                 if (ch == '-') ch = '_';
                             return n;
                         });

TEST(SegmentRemesh, TwoPhasesKeepLabelsLocksAndReachThirtyDegrees) {
    const std::string path = mesh_path("elephant");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
    const MeshArrays in = read_mesh(path);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    // Two segments split by the plane x = median of the face centroids.
    std::vector<double> xs;
    for (int f = 0; f < mesh.faces_size(); ++f) xs.push_back(mesh.position(mesh.face_vertices(f)[0]).x());
    std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
    const double cut = xs[xs.size() / 2];
    for (int f = 0; f < mesh.faces_size(); ++f) {
        const auto t = mesh.face_vertices(f);
        const double cx = (mesh.position(t[0]).x() + mesh.position(t[1]).x() + mesh.position(t[2]).x()) / 3;
        mesh.set_label(f, cx > cut ? 1 : 0);
    }
    const int user_locked = 7;
    mesh.set_locked(user_locked, true);
    const Vec3 locked_position = mesh.position(user_locked);

    RemeshOptions rar;
    rar.mode = RemeshOptions::Mode::Adaptive;  // a tight sizing tolerance keeps phase 1 close to the input
    rar.tolerance = 0.0005 * bounding_box_diagonal(in.V);
    rar.iterations = 5;
    SmallAngleOptions angles;
    const SegmentRemeshReport r = segment_remesh(mesh, rar, angles);
    EXPECT_EQ(mesh.check_invariants(true), "");
    EXPECT_GT(r.boundary_edges, 0);
    EXPECT_EQ(r.angles.bad_after, 0) << r.angles.bad_after << " triangles below 30 degrees";
    const Points V = mesh.points();
    const Faces F = mesh.faces();
    EXPECT_EQ((face_min_angles(V, F).array() < 30.0).count(), r.angles.bad_after);
    const double h = hausdorff_percent(in.V, in.F, V, F);
    EXPECT_LE(h, 0.3);
    // The caller's lock survives both phases, the phase-1 locks do not.
    int locked = 0;
    bool found = false;
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        if (!mesh.is_locked(v)) continue;
        ++locked;
        found |= mesh.position(v) == locked_position;
    }
    EXPECT_EQ(locked, 1);
    EXPECT_TRUE(found);
    // Both segments survive, still on their side of the cut away from it.
    const double diag = bounding_box_diagonal(in.V);
    int wrong = 0, seen[2] = {0, 0};
    for (int f = 0; f < mesh.faces_size(); ++f) {
        const auto t = mesh.face_vertices(f);
        const double cx = (mesh.position(t[0]).x() + mesh.position(t[1]).x() + mesh.position(t[2]).x()) / 3;
        ++seen[mesh.label(f)];
        if (std::abs(cx - cut) > 0.02 * diag && mesh.label(f) != (cx > cut ? 1 : 0)) ++wrong;
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(seen[0], 0);
    EXPECT_GT(seen[1], 0);
    std::printf(
        "[segment_remesh elephant] #v %d -> %d, RAR min angle %.2f, bad %d -> %d, min angle %.2f, "
        "hausdorff %.3f%%, %.2f s\n",
        static_cast<int>(in.V.rows()), mesh.n_vertices(), r.remesh.min_angle, r.angles.bad_before, r.angles.bad_after,
        r.angles.min_angle_after, h, r.seconds);
}

TEST(SmallAngles, LockedVerticesStayAndBordersKeepTheirShape) {
    const std::string path = mesh_path("lion-head");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
    const MeshArrays in = read_mesh(path);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    // Border polyline of the input, and a lock on every 10th vertex.
    std::vector<std::pair<Vec3, Vec3>> border;
    for (int e = 0; e < mesh.edges_size(); ++e)
        if (mesh.is_border_edge(e))
            border.emplace_back(mesh.position(mesh.to_vertex(2 * e)), mesh.position(mesh.to_vertex(2 * e + 1)));
    ASSERT_FALSE(border.empty());
    std::vector<Vec3> locked;
    for (int v = 0; v < mesh.vertices_size(); v += 10) {
        mesh.set_locked(v, true);
        locked.push_back(mesh.position(v));
    }
    for (int f = 0; f < mesh.faces_size(); ++f) mesh.set_label(f, f % 3);
    const AabbTree reference(in.V, in.F);
    SmallAngleOptions options;
    const SmallAngleReport r = remove_small_angles(mesh, reference, options);
    EXPECT_EQ(mesh.check_invariants(true), "");
    const double max_error = 0.002 * bounding_box_diagonal(in.V);

    std::vector<Vec3> locked_after;
    for (int v = 0; v < mesh.vertices_size(); ++v)
        if (mesh.is_locked(v)) locked_after.push_back(mesh.position(v));
    ASSERT_EQ(locked_after.size(), locked.size());
    for (const Vec3& p : locked) EXPECT_NE(std::find(locked_after.begin(), locked_after.end(), p), locked_after.end());

    double worst = 0;
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        if (!mesh.is_border_vertex(v)) continue;
        double best = std::numeric_limits<double>::infinity();
        for (const auto& [a, b] : border) {
            const double t = std::clamp((mesh.position(v) - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
            best = std::min(best, (a + t * (b - a) - mesh.position(v)).norm());
        }
        worst = std::max(worst, best);
    }
    EXPECT_LE(worst, max_error) << "a border vertex left the input's border";
    std::set<int> labels;
    for (int f = 0; f < mesh.faces_size(); ++f) labels.insert(mesh.label(f));
    EXPECT_EQ(labels, (std::set<int>{0, 1, 2}));
    std::printf("[lion-head locked] bad %d -> %d (locks on every 10th vertex), border deviation %.2g of %.2g\n",
                r.bad_before, r.bad_after, worst, max_error);
}

TEST(SmallAngles, RejectsBadOptionsNamingThem) {
    const MeshArrays s = icosphere(1);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    auto message = [&](SmallAngleOptions o) {
        try {
            remove_small_angles(mesh, reference, o);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    SmallAngleOptions o;
    o.min_angle_deg = 60;
    EXPECT_NE(message(o).find("min_angle_deg must be in (0, 60)"), std::string::npos);
    o = {};
    for (double bad : {60.0, 181.0, std::nan("")}) {
        o.max_angle_deg = bad;
        EXPECT_NE(message(o).find("max_angle_deg must be in (60, 180]"), std::string::npos) << bad;
    }
    o = {};
    o.max_error = -1;
    EXPECT_NE(message(o).find("max_error"), std::string::npos);
    o = {};
    o.quality_sweeps = -1;
    EXPECT_NE(message(o).find("quality_sweeps must be in [0, 100]"), std::string::npos);
}

TEST(SmallAngles, QualityPassRaisesQualityKeepingAnglesAndBound) {
    // An icosphere with its vertices jittered along the sphere: bad angles and uneven triangles.
    MeshArrays s = icosphere(3);
    for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
        const Vec3 p = s.V.row(i).transpose();
        const Vec3 t1 = p.unitOrthogonal(), t2 = p.cross(t1).normalized();
        const double a = 0.03 * std::sin(12.9898 * i), b = 0.03 * std::cos(78.233 * i);
        s.V.row(i) = (p + a * t1 + b * t2).normalized().transpose();
    }
    const AabbTree reference(s.V, s.F);
    const double max_error = 0.002 * bounding_box_diagonal(s.V);
    double q_avg[2] = {0, 0};
    for (int sweeps : {0, 1}) {
        SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
        SmallAngleOptions o;
        o.quality_sweeps = sweeps;
        const SmallAngleReport r = remove_small_angles(mesh, reference, o);
        EXPECT_EQ(mesh.check_invariants(), "");
        EXPECT_EQ(r.bad_after, 0);
        EXPECT_EQ(r.wide_after, 0);
        EXPECT_EQ(r.quality_moves > 0, sweeps > 0);
        const Points V = mesh.points();
        const Faces F = mesh.faces();
        const QualityReport q = quality(V, F);
        EXPECT_GE(q.angle_min, o.min_angle_deg);
        EXPECT_LE(q.angle_max, o.max_angle_deg);
        EXPECT_LE(hausdorff_distance(s.V, s.F, V, F), 1.5 * max_error);
        q_avg[sweeps] = q.q_avg;
    }
    EXPECT_GT(q_avg[1], q_avg[0] + 0.005) << "the quality pass must raise Q_avg";
    std::printf("[jittered icosphere] Q_avg %.4f without the quality pass, %.4f with\n", q_avg[0], q_avg[1]);
}

TEST(SmallAngles, SplitsLongThinFacesOfABoxWhoseChildrenAreWide) {
    // A 0.4 x 0.4 x 4 beam of 12 triangles: its long sides are 5.7-degree slivers. Only splits
    // repair them, and the first split's child across the long side is wider than max_angle.
    MeshArrays s = box(1);
    for (Eigen::Index i = 0; i < s.V.rows(); ++i) s.V.row(i).array() *= Eigen::Array3d(0.4, 0.4, 4.0).transpose();
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    const SmallAngleReport r = remove_small_angles(mesh, reference);
    EXPECT_GT(r.bad_before, 0);
    EXPECT_GT(r.splits, 0);
    EXPECT_EQ(r.bad_after, 0);
    EXPECT_GE(r.min_angle_after, 30.0);
    EXPECT_EQ(mesh.check_invariants(), "");
    // The bound is held at sampled points (vertices, centroids, midpoints): between them, at the
    // beam's creases, the surface may stray a little farther.
    EXPECT_LE(hausdorff_percent(s.V, s.F, mesh.points(), mesh.faces()), 0.4);
}

TEST(SmallAngles, QualityPassLeavesNoRingWhoseSummedQualityASmallStepRaises) {
    // A jittered flat grid (no move costs error): the summed-Q sweeps move a vertex to its
    // ring's centre or halfway, and the optimum of the ring's summed Q lies near the centre, not
    // at it. After the pass, a step of 1/32 of the ring's mean edge in the plane raises the ring's
    // summed Q by 1e-3 or more, its smallest Q, smallest angle and largest angle kept, at few
    // interior vertices.
    MeshArrays s = grid(24, 24);
    const double cell = 1.0 / 24;
    for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
        const double x = s.V(i, 0), y = s.V(i, 1);
        if (x < 1e-9 || y < 1e-9 || x > 1 - 1e-9 || y > 1 - 1e-9) continue;  // the border stays straight
        s.V(i, 0) += 0.3 * cell * std::sin(12.9898 * i), s.V(i, 1) += 0.3 * cell * std::cos(78.233 * i);
    }
    const AabbTree reference(s.V, s.F);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    SmallAngleOptions o;
    const SmallAngleReport r = remove_small_angles(mesh, reference, o);
    ASSERT_EQ(r.bad_after, 0);
    int gaining = 0, vertices = 0;
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        if (mesh.is_deleted_vertex(v) || mesh.is_isolated(v) || mesh.is_border_vertex(v)) continue;
        ++vertices;
        std::vector<std::pair<int, int>> ring;  // the far edge of each face of v
        double length = 0;
        mesh.for_each_outgoing(v, [&](int h) {
            ring.emplace_back(mesh.to_vertex(h), mesh.to_vertex(mesh.next(h)));
            length += (mesh.position(mesh.to_vertex(h)) - mesh.position(v)).norm();
        });
        length /= ring.size();
        struct Bars {
            double sum = 0, q = 1, lo = 180, hi = 0;
        };
        auto bars = [&](const Vec3& p) {
            Bars b;
            for (const auto& [i, j] : ring) {
                const double q = triangle_quality(p, mesh.position(i), mesh.position(j));
                const AngleRange a = triangle_angle_range(p, mesh.position(i), mesh.position(j));
                b.sum += q, b.q = std::min(b.q, q), b.lo = std::min(b.lo, a.min), b.hi = std::max(b.hi, a.max);
            }
            return b;
        };
        const Bars before = bars(mesh.position(v));
        const Vec3 n = mesh.vertex_normal(v), t1 = n.unitOrthogonal(), t2 = n.cross(t1);
        for (int k = 0; k < 6; ++k) {
            const double phi = 2 * M_PI * k / 6;
            const Vec3 q =
                reference.closest_point(mesh.position(v) + length / 32 * (std::cos(phi) * t1 + std::sin(phi) * t2))
                    .point;
            const Bars after = bars(q);
            if (after.sum >= before.sum + 1e-3 && after.q >= before.q &&
                after.lo >= std::max(before.lo, o.min_angle_deg) && after.hi <= std::max(before.hi, 90.0)) {
                ++gaining;
                break;
            }
        }
    }
    std::printf("[jittered grid] %d of %d interior vertices gain by a small step\n", gaining, vertices);
    EXPECT_LT(gaining, vertices / 20);  // 34 of 247 with the sweeps alone
}
