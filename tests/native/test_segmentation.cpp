#include "livewire/livewire.h"
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "mesh/primitives.h"
#include "remeshing/defaults.h"
#include "segmentation/segmentation.h"

#include "section_curve.h"
#include "shared_meshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>

using namespace lwr;
using lwr::test::section_controls;

namespace {

// ---------------------------------------------------------------------------------------------
// Test curves: sections of a mesh with a plane (a stand-in for traced curves).

//! Every connected piece of the section of (V, F) with the plane n.x = d, as curves through the
//! crossed edges (closed loops, or open where the section meets the border). No vertex may lie on
//! the plane.
std::vector<Curve> plane_sections(const Points& V, const Faces& F, const Vec3& n, double d) {
    const SurfaceMesh m = SurfaceMesh::from_arrays(V, F);
    auto f = [&](int v) { return n.dot(m.position(v)) - d; };
    for (int v = 0; v < m.vertices_size(); ++v)
        if (std::abs(f(v)) < 1e-12) throw std::logic_error("plane_sections: a vertex lies on the plane");
    auto crossed = [&](int h) { return (f(m.from_vertex(h)) > 0) != (f(m.to_vertex(h)) > 0); };
    auto point = [&](int h) {
        const int a = m.from_vertex(h), b = m.to_vertex(h);
        CurvePoint p;
        p.edge_v0 = a;
        p.edge_v1 = b;
        p.t = f(a) / (f(a) - f(b));
        p.position = (1 - p.t) * m.position(a) + p.t * m.position(b);
        return p;
    };
    // From halfedge h (crossed, inside its face), the other crossed halfedge of that face.
    auto exit = [&](int h) {
        for (int g = m.next(h); g != h; g = m.next(g))
            if (crossed(g)) return g;
        return -1;
    };
    std::vector<uint8_t> used(m.edges_size(), 0);
    std::vector<Curve> curves;
    auto trace = [&](int h0) {
        Curve c;
        int h = h0;
        while (true) {
            used[SurfaceMesh::edge(h)] = 1;
            c.points.push_back(point(h));
            if (m.is_border_halfedge(h)) break;
            const int g = SurfaceMesh::opposite(exit(h));
            if (SurfaceMesh::edge(g) == SurfaceMesh::edge(h0)) {
                c.closed = true;
                break;
            }
            h = g;
        }
        curves.push_back(c);
    };
    // Open pieces start at a border edge, walking into the mesh.
    for (int e = 0; e < m.edges_size(); ++e) {
        const int h = SurfaceMesh::halfedge_of_edge(e, 0);
        if (used[e] || !crossed(h) || !m.is_border_edge(e)) continue;
        trace(m.is_border_halfedge(h) ? SurfaceMesh::opposite(h) : h);
    }
    for (int e = 0; e < m.edges_size(); ++e) {
        const int h = SurfaceMesh::halfedge_of_edge(e, 0);
        if (!used[e] && crossed(h)) trace(h);
    }
    return curves;
}

//! The piece of plane_sections() passing nearest to q.
Curve section_near(const Points& V, const Faces& F, const Vec3& n, double d, const Vec3& q) {
    const auto curves = plane_sections(V, F, n, d);
    double best = INFINITY;
    Curve pick;
    for (const Curve& c : curves)
        for (const CurvePoint& p : c.points)
            if ((p.position - q).norm() < best) best = (p.position - q).norm(), pick = c;
    return pick;
}

MeshArrays rotated_sphere(int level) {
    MeshArrays s = icosphere(level);
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(0.13, Vec3::UnitX()) * Eigen::AngleAxisd(0.29, Vec3::UnitY())).toRotationMatrix();
    for (int i = 0; i < s.V.rows(); ++i) s.V.row(i) = (R * s.V.row(i).transpose()).transpose();
    return s;
}

// ---------------------------------------------------------------------------------------------
// Checks on a result

Vec3 centroid(const Points& V, const Faces& F, int f) {
    return (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
}

std::vector<int> boundary_vertices(const SurfaceMesh& m) {
    std::set<int> vs;
    for (int e = 0; e < m.edges_size(); ++e)
        if (m.is_feature(e)) {
            vs.insert(m.to_vertex(2 * e));
            vs.insert(m.from_vertex(2 * e));
        }
    return {vs.begin(), vs.end()};
}

int count_features(const SurfaceMesh& m) {
    int n = 0;
    for (int e = 0; e < m.edges_size(); ++e) n += m.is_feature(e);
    return n;
}

using PosKey = std::array<double, 9>;
PosKey face_key(const Points& V, int a, int b, int c) {
    std::array<std::array<double, 3>, 3> p;
    for (int i = 0; i < 3; ++i) {
        const int v = i == 0 ? a : i == 1 ? b : c;
        p[i] = {V(v, 0), V(v, 1), V(v, 2)};
    }
    std::sort(p.begin(), p.end());
    return {p[0][0], p[0][1], p[0][2], p[1][0], p[1][1], p[1][2], p[2][0], p[2][1], p[2][2]};
}

//! Triangles touching the boundary with an angle below min_angle that the input did not have.
//! With `local`, a triangle only counts if its smallest angle is also below that of every input
//! triangle around its unmoved input vertices (it made the neighbourhood worse than the input).
int new_small_angle_faces(const MeshArrays& in, const SurfaceMesh& m, double min_angle, bool local = false) {
    std::set<PosKey> input;
    std::map<std::array<double, 3>, double> input_vertex_angle;
    for (int f = 0; f < in.F.rows(); ++f) {
        input.insert(face_key(in.V, in.F(f, 0), in.F(f, 1), in.F(f, 2)));
        const double a = triangle_min_angle(in.V.row(in.F(f, 0)), in.V.row(in.F(f, 1)), in.V.row(in.F(f, 2)));
        for (int i = 0; i < 3; ++i) {
            const int v = in.F(f, i);
            auto [it, fresh] = input_vertex_angle.emplace(std::array<double, 3>{in.V(v, 0), in.V(v, 1), in.V(v, 2)}, a);
            it->second = std::min(it->second, a);
        }
    }
    const Points V = m.points();
    const Faces F = m.faces();
    std::vector<uint8_t> on(V.rows(), 0);
    for (int v : boundary_vertices(m)) on[v] = 1;
    int count = 0;
    for (int f = 0; f < F.rows(); ++f) {
        if (!on[F(f, 0)] && !on[F(f, 1)] && !on[F(f, 2)]) continue;
        const double a = triangle_min_angle(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
        if (a >= min_angle || input.count(face_key(V, F(f, 0), F(f, 1), F(f, 2)))) continue;
        double reference = min_angle;
        for (int i = 0; local && i < 3; ++i) {
            const auto it = input_vertex_angle.find({V(F(f, i), 0), V(F(f, i), 1), V(F(f, i), 2)});
            if (it != input_vertex_angle.end()) reference = std::min(reference, it->second);
        }
        count += a < reference;
    }
    return count;
}

double distance_to_curve(const Curve& c, const Vec3& q) {
    double best = INFINITY;
    const int n = static_cast<int>(c.points.size());
    for (int i = 0; i + (c.closed ? 0 : 1) < n; ++i) {
        const Vec3 a = c.points[i].position, b = c.points[(i + 1) % n].position;
        const double u = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + u * (b - a) - q).norm());
    }
    return best;
}

//! Largest distance of the constrained edges (ends and midpoints) from the nearest curve.
double boundary_deviation(const SurfaceMesh& m, const std::vector<Curve>& curves) {
    double worst = 0;
    for (int e = 0; e < m.edges_size(); ++e) {
        if (!m.is_feature(e)) continue;
        const Vec3 a = m.position(m.from_vertex(2 * e)), b = m.position(m.to_vertex(2 * e));
        for (const Vec3& q : {a, b, Vec3(0.5 * (a + b))}) {
            double d = INFINITY;
            for (const Curve& c : curves) d = std::min(d, distance_to_curve(c, q));
            worst = std::max(worst, d);
        }
    }
    return worst;
}

//! Every face's label agrees with the side of the plane its centroid is on.
void expect_split_by_plane(const SurfaceMesh& m, const Vec3& n, double d) {
    const Points V = m.points();
    const Faces F = m.faces();
    const Labels L = m.labels();
    std::map<int, int> side_of_label;
    int disagree = 0;
    for (int f = 0; f < F.rows(); ++f) {
        const int side = n.dot(centroid(V, F, f)) > d;
        auto [it, fresh] = side_of_label.emplace(L(f), side);
        disagree += it->second != side;
    }
    EXPECT_EQ(disagree, 0);
    EXPECT_EQ(side_of_label.size(), 2u);
}

SegmentOptions with(SegmentOptions::Method method) {
    SegmentOptions o;
    o.method = method;
    return o;
}

//! Without the error bound: on the coarse test spheres the curve can only be followed exactly
//! (and without new small angles) by moving the surface more than the default bound allows.
SegmentOptions unbounded(SegmentOptions::Method method) {
    SegmentOptions o = with(method);
    o.max_error = std::numeric_limits<double>::infinity();
    return o;
}

int nearest_vertex(const Points& V, const Vec3& q) {
    int best = 0;
    for (int i = 1; i < V.rows(); ++i)
        if ((V.row(i).transpose() - q).norm() < (V.row(best).transpose() - q).norm()) best = i;
    return best;
}

//! Control vertices: the vertices nearest to `count` evenly spaced points of a curve.
std::vector<int> controls_along(const Points& V, const Curve& c, int count) {
    std::vector<int> controls;
    for (int k = 0; k < count; ++k)
        controls.push_back(nearest_vertex(V, c.points[k * c.points.size() / count].position));
    return controls;
}

//! Faces across an edge that is not constrained have the same label.
int label_disagreements(const SurfaceMesh& m) {
    int n = 0;
    for (int e = 0; e < m.edges_size(); ++e) {
        const int f0 = m.face(SurfaceMesh::halfedge_of_edge(e, 0)), f1 = m.face(SurfaceMesh::halfedge_of_edge(e, 1));
        n += f0 >= 0 && f1 >= 0 && !m.is_feature(e) && m.label(f0) != m.label(f1);
    }
    return n;
}

const SegmentOptions::Method kMethods[] = {SegmentOptions::Method::Refine, SegmentOptions::Method::Cut};

//! Refine and cut on the same curves, each valid, without gaps and with its boundary on the
//! curves, and agreeing on the regions. Returns the results in kMethods order.
std::vector<SegmentResult> segment_both_ways(const MeshArrays& mesh, const std::vector<Curve>& curves,
                                             const std::string& name) {
    std::vector<SegmentResult> results;
    for (auto method : kMethods) {
        results.push_back(segment(mesh.V, mesh.F, curves, with(method)));
        const SegmentResult& r = results.back();
        SCOPED_TRACE(name + (method == SegmentOptions::Method::Cut ? " cut" : " refine"));
        EXPECT_EQ(r.mesh.check_invariants(true), "");
        EXPECT_EQ(r.gaps, 0);
        EXPECT_LT(boundary_deviation(r.mesh, curves), 0.5 * mean_edge_length(r.mesh));
    }
    EXPECT_EQ(results[0].segments, results[1].segments) << name << ": refine and cut disagree on the regions";
    return results;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TEST(Segmentation, SphereEquatorGivesTwoHalves) {
    const MeshArrays s = rotated_sphere(3);
    const std::vector<Curve> curves = plane_sections(s.V, s.F, Vec3::UnitZ(), 0.0);
    ASSERT_EQ(curves.size(), 1u);
    ASSERT_TRUE(curves[0].closed);
    for (auto method : kMethods) {
        const SegmentResult r = segment(s.V, s.F, curves, unbounded(method));
        const SurfaceMesh& m = r.mesh;
        EXPECT_EQ(m.check_invariants(true), "");
        EXPECT_EQ(r.segments, 2);
        EXPECT_EQ(r.gaps, 0);
        EXPECT_EQ(r.unlabeled_left, 0);
        expect_split_by_plane(m, Vec3::UnitZ(), 0.0);
        for (int v : boundary_vertices(m)) EXPECT_LT(std::abs(m.position(v).z()), 1e-9) << v;
        if (method == SegmentOptions::Method::Refine) {
            EXPECT_EQ(r.small_angle_faces, 0);
            EXPECT_EQ(new_small_angle_faces(s, m, 20.0), 0);
            EXPECT_LE(r.added_vertices, static_cast<int>(curves[0].points.size()) / 2);
        } else {
            EXPECT_EQ(r.added_vertices, static_cast<int>(curves[0].points.size()));
        }
    }
}

TEST(Segmentation, BoxCutAroundOneFace) {
    const MeshArrays b = box(4);
    // A plane section just below the top face, and the rim of the top face itself (vertex points).
    const std::vector<Curve> section = plane_sections(b.V, b.F, Vec3::UnitZ(), 0.7);
    ASSERT_EQ(section.size(), 1u);
    Curve rim;
    rim.closed = true;
    std::vector<std::pair<double, int>> around;
    for (int v = 0; v < b.V.rows(); ++v)
        if (b.V(v, 2) == 1.0 && (std::abs(b.V(v, 0)) == 1.0 || std::abs(b.V(v, 1)) == 1.0))
            around.push_back({std::atan2(b.V(v, 1), b.V(v, 0)), v});
    std::sort(around.begin(), around.end());
    for (const auto& [angle, v] : around) {
        CurvePoint p;
        p.vertex = v;
        p.position = b.V.row(v);
        rim.points.push_back(p);
    }
    for (auto method : kMethods) {
        for (const auto& [curves, height] : {std::pair{section, 0.7}, std::pair{std::vector<Curve>{rim}, 0.99}}) {
            const SegmentResult r = segment(b.V, b.F, curves, with(method));
            EXPECT_EQ(r.mesh.check_invariants(true), "");
            EXPECT_EQ(r.segments, 2);
            EXPECT_EQ(r.gaps, 0);
            expect_split_by_plane(r.mesh, Vec3::UnitZ(), height);
        }
    }
    // The rim runs along edges: nothing to change.
    const SegmentResult r = segment(b.V, b.F, {rim});
    EXPECT_EQ(r.added_vertices, 0);
    EXPECT_EQ(r.mesh.points(), b.V);
    EXPECT_EQ(count_features(r.mesh), static_cast<int>(rim.points.size()));
}

// Every face of a box is flat, so any change of its surface cuts a crease: refine must not.
TEST(Segmentation, BoxCreasesAreNotCut) {
    const MeshArrays b = box(5);
    for (const Vec3& n : {Vec3(0.35, 0.25, 1.0), Vec3(1.0, 0.6, 0.3), Vec3(0.2, 1.0, -0.45)}) {
        const std::vector<Curve> curves = plane_sections(b.V, b.F, n.normalized(), 0.11);
        ASSERT_EQ(curves.size(), 1u);
        const SegmentResult r = segment(b.V, b.F, curves);
        EXPECT_EQ(r.mesh.check_invariants(true), "");
        EXPECT_EQ(r.segments, 2);
        const Points V = r.mesh.points();
        const Faces F = r.mesh.faces();
        EXPECT_LT(hausdorff_distance(b.V, b.F, V, F), 1e-9) << "plane normal " << n.transpose();
    }
}

TEST(Segmentation, CrossingCurvesMakeJunctions) {
    const MeshArrays s = rotated_sphere(3);
    const std::vector<Curve> equator = plane_sections(s.V, s.F, Vec3::UnitZ(), 0.0);
    const std::vector<Curve> meridian = plane_sections(s.V, s.F, Vec3(1, 0.1, 0.05).normalized(), 0.0);
    ASSERT_EQ(equator.size(), 1u);
    ASSERT_EQ(meridian.size(), 1u);
    for (auto method : kMethods) {
        const SegmentResult r = segment(s.V, s.F, {equator[0], meridian[0]}, with(method));
        const SurfaceMesh& m = r.mesh;
        EXPECT_EQ(m.check_invariants(true), "");
        EXPECT_EQ(r.segments, 4);
        EXPECT_EQ(r.gaps, 0);
        int junctions = 0;
        for (int v = 0; v < m.vertices_size(); ++v) {
            int k = 0;
            m.for_each_outgoing(v, [&](int h) { k += m.is_feature(SurfaceMesh::edge(h)); });
            junctions += k >= 4;
        }
        EXPECT_EQ(junctions, 2);
    }
}

TEST(Segmentation, OpenCurveSeparatesNothing) {
    const MeshArrays s = rotated_sphere(3);
    Curve half = plane_sections(s.V, s.F, Vec3::UnitZ(), 0.0)[0];
    half.closed = false;
    half.points.resize(half.points.size() / 2);
    for (auto method : kMethods) {
        const SegmentResult r = segment(s.V, s.F, {half}, with(method));
        EXPECT_EQ(r.mesh.check_invariants(true), "");
        EXPECT_EQ(r.segments, 1);
        EXPECT_EQ(r.gaps, 0);
        EXPECT_GT(count_features(r.mesh), static_cast<int>(half.points.size()) / 4);
        EXPECT_LT(boundary_deviation(r.mesh, {half}), 0.5 * mean_edge_length(r.mesh));
    }
}

TEST(Segmentation, NoCurvesIsOneSegment) {
    const MeshArrays s = icosphere(2);
    const SegmentResult r = segment(s.V, s.F, {});
    EXPECT_EQ(r.segments, 1);
    EXPECT_EQ(r.mesh.points(), s.V);
    EXPECT_EQ(r.mesh.faces(), s.F);
    EXPECT_EQ(r.mesh.labels(), Labels::Zero(s.F.rows()));
}

TEST(Segmentation, RejectsBadCurves) {
    const MeshArrays s = rotated_sphere(2);
    const Curve good = plane_sections(s.V, s.F, Vec3::UnitZ(), 0.0)[0];
    auto expect_message = [&](Curve c, const char* what) {
        try {
            segment(s.V, s.F, {good, c});
            ADD_FAILURE() << "accepted: " << what;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("curve 1"), std::string::npos) << e.what();
        }
    };
    Curve c = good;
    c.points[3].vertex = static_cast<int>(s.V.rows());
    expect_message(c, "does not exist");
    c = good;
    c.points[2].edge_v1 = c.points[2].edge_v0;
    expect_message(c, "does not exist");
    c = good;
    c.points[4].t = 1.0;
    expect_message(c, "outside (0, 1)");
    c = good;
    std::swap(c.points[1], c.points[5]);
    expect_message(c, "no common face");
    c = good;
    c.points.resize(2);
    expect_message(c, "at least 3");
}

TEST(Segmentation, LionHeadEarTable1) {
    MeshArrays lion;
    if (!lwr::test::load_shared_mesh("lion-head.off", lion)) GTEST_SKIP() << "lion-head.off absent";
    // The base of the left ear: the section with the plane y = 0.40 around it.
    const Curve ear = section_near(lion.V, lion.F, Vec3::UnitY(), 0.40, Vec3(-0.31, 0.40, 0.11));
    ASSERT_TRUE(ear.closed);
    const QualityReport in = quality(lion.V, lion.F);
    auto row = [](const char* name, const QualityReport& q, double ms) {
        printf(
            "%-8s #v %5d  Qmin %.4f  Qavg %.4f  theta_min %6.2f  mean %5.1f  theta_max %6.1f  <30 %5.1f%%  "
            "regular %5.1f%%  %.1f ms\n",
            name, q.vertices, q.q_min, q.q_avg, q.angle_min, q.angle_min_avg, q.angle_max, q.small_angle_percent,
            q.regular_percent, ms);
    };
    printf("lion-head, left ear base: %zu curve points\n", ear.points.size());
    row("Input", in, 0);
    for (auto method : kMethods) {
        const auto t0 = std::chrono::steady_clock::now();
        const SegmentResult r = segment(lion.V, lion.F, {ear}, with(method));
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const SurfaceMesh& m = r.mesh;
        const QualityReport q = quality(m.points(), m.faces());
        row(method == SegmentOptions::Method::Cut ? "cut" : "refine", q, ms);
        EXPECT_EQ(m.check_invariants(true), "");
        EXPECT_EQ(r.segments, 2);
        EXPECT_EQ(r.gaps, 0);
        EXPECT_LT(boundary_deviation(m, {ear}), 0.5 * mean_edge_length(m));
        if (method == SegmentOptions::Method::Refine) {
            EXPECT_LE(r.added_vertices, 0.005 * lion.V.rows());
            EXPECT_NEAR(q.q_avg, in.q_avg, 0.005);
            EXPECT_NEAR(q.small_angle_percent, in.small_angle_percent, 0.5);
            EXPECT_NEAR(q.regular_percent, in.regular_percent, 0.5);
            printf("refine: %d vertices translated, %d new triangles near the curve below 20 degrees\n",
                   r.moved_vertices, new_small_angle_faces(lion, m, 20.0));
            EXPECT_EQ(new_small_angle_faces(lion, m, 20.0), 0);
        } else {
            EXPECT_LT(q.angle_min, 0.5 * in.angle_min);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Curves traced by the live-wire

TEST(Segmentation, TracedLoopsOnSphereCross) {
    const MeshArrays s = rotated_sphere(3);
    const LiveWire lw(s.V, s.F);
    const Curve equator = plane_sections(s.V, s.F, Vec3::UnitZ(), 0.0)[0];
    const Curve meridian = plane_sections(s.V, s.F, Vec3(1, 0.1, 0.05).normalized(), 0.0)[0];
    const Curve a = lw.trace(controls_along(s.V, equator, 5), true);
    const Curve b = lw.trace(controls_along(s.V, meridian, 5), true);
    for (auto method : kMethods) {
        const SegmentResult one = segment(s.V, s.F, {a}, unbounded(method));
        EXPECT_EQ(one.mesh.check_invariants(true), "");
        EXPECT_EQ(one.segments, 2);
        EXPECT_EQ(one.gaps, 0);
        EXPECT_LT(boundary_deviation(one.mesh, {a}), 0.5 * mean_edge_length(one.mesh));
        const SegmentResult two = segment(s.V, s.F, {a, b}, unbounded(method));
        EXPECT_EQ(two.mesh.check_invariants(true), "");
        EXPECT_EQ(two.segments, 4);
        EXPECT_EQ(two.gaps, 0);
        EXPECT_LT(boundary_deviation(two.mesh, {a, b}), 0.5 * mean_edge_length(two.mesh));
        if (method == SegmentOptions::Method::Refine) {
            EXPECT_EQ(new_small_angle_faces(s, one.mesh, 20.0, true), 0);
        }
    }
}

TEST(Segmentation, LionHeadEarTraced) {
    MeshArrays lion;
    if (!lwr::test::load_shared_mesh("lion-head.off", lion)) GTEST_SKIP() << "lion-head.off absent";
    const Curve section = section_near(lion.V, lion.F, Vec3::UnitY(), 0.40, Vec3(-0.31, 0.40, 0.11));
    const LiveWire lw(lion.V, lion.F);
    const Curve ear = lw.trace(controls_along(lion.V, section, 5), true);
    const QualityReport in = quality(lion.V, lion.F);
    printf("lion-head, left ear base traced through 5 control vertices: %zu curve points\n", ear.points.size());
    for (auto method : kMethods) {
        const auto t0 = std::chrono::steady_clock::now();
        const SegmentResult r = segment(lion.V, lion.F, {ear}, with(method));
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const SurfaceMesh& m = r.mesh;
        const QualityReport q = quality(m.points(), m.faces());
        printf(
            "%-8s #v %5d  Qmin %.4f  Qavg %.4f  theta_min %6.2f  mean %5.1f  theta_max %6.1f  <30 %5.1f%%  "
            "regular %5.1f%%  %.1f ms\n",
            method == SegmentOptions::Method::Cut ? "cut" : "refine", q.vertices, q.q_min, q.q_avg, q.angle_min,
            q.angle_min_avg, q.angle_max, q.small_angle_percent, q.regular_percent, ms);
        EXPECT_EQ(m.check_invariants(true), "");
        EXPECT_EQ(r.segments, 2);
        EXPECT_EQ(r.gaps, 0);
        EXPECT_LT(boundary_deviation(m, {ear}), 0.5 * mean_edge_length(m));
        if (method == SegmentOptions::Method::Refine) {
            EXPECT_LE(r.added_vertices, 0.005 * lion.V.rows());
            EXPECT_NEAR(q.q_avg, in.q_avg, 0.005);
            EXPECT_NEAR(q.small_angle_percent, in.small_angle_percent, 0.5);
            EXPECT_NEAR(q.regular_percent, in.regular_percent, 0.5);
            EXPECT_EQ(new_small_angle_faces(lion, m, 20.0), 0);
        }
    }
}

// The bench's curve rule on every shared mesh (bench/pipeline_table.py): the section loop with the
// plane across the longest bounding-box axis at 75 %, traced closed through 6 control vertices.
// Refine meets Table 1's aims there: no new triangle below 20 degrees at the new boundary (camel
// and mannequin-devil have needle regions, lion-head a curve that runs back along itself), at most
// 0.5 % more vertices, the input's Q_avg, share below 30 degrees and regular share.
TEST(Segmentation, SectionLoopOnEverySharedMesh) {
    for (const char* name :
         {"camel.off", "elephant.off", "fandisk.off", "knot1.off", "lion-head.off", "mannequin-devil.off"}) {
        MeshArrays mesh;
        if (!lwr::test::load_shared_mesh(name, mesh)) continue;
        const auto t0 = std::chrono::steady_clock::now();
        const LiveWire lw(mesh.V, mesh.F);
        const auto t1 = std::chrono::steady_clock::now();
        const std::vector<Curve> curves = {lw.trace(section_controls(mesh.V, mesh.F), true)};
        const auto t2 = std::chrono::steady_clock::now();
        const auto results = segment_both_ways(mesh, curves, name);
        const auto t3 = std::chrono::steady_clock::now();
        const SegmentResult& r = results[0];  // refine
        SCOPED_TRACE(name);
        const QualityReport in = quality(mesh.V, mesh.F), q = quality(r.mesh.points(), r.mesh.faces());
        EXPECT_LE(r.added_vertices, 0.005 * mesh.V.rows());
        EXPECT_NEAR(q.q_avg, in.q_avg, 0.005);
        EXPECT_NEAR(q.small_angle_percent, in.small_angle_percent, 0.5);
        EXPECT_NEAR(q.regular_percent, in.regular_percent, 0.5);
        EXPECT_EQ(new_small_angle_faces(mesh, r.mesh, 20.0), 0);
        EXPECT_EQ(r.small_angle_faces, 0);
        EXPECT_EQ(label_disagreements(r.mesh), 0);
        // The surface barely changes: it moves by less than a third of a mean edge.
        EXPECT_LT(hausdorff_distance(mesh.V, mesh.F, r.mesh.points(), r.mesh.faces()),
                  0.35 * mean_edge_length(SurfaceMesh::from_arrays(mesh.V, mesh.F)));
        auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
        printf(
            "%s: %zu curve points; refine +%d vertices, %d moved, Qavg %+.4f, <30 %+.2f, regular %+.2f; "
            "live-wire build %.0f ms, trace %.0f ms, refine + cut %.0f ms\n",
            name, curves[0].points.size(), r.added_vertices, r.moved_vertices, q.q_avg - in.q_avg,
            q.small_angle_percent - in.small_angle_percent, q.regular_percent - in.regular_percent, ms(t0, t1),
            ms(t1, t2), ms(t2, t3));
    }
}

// Refine never takes the surface off the input by more than a small share of the error bound,
// and the control vertices stay exactly where they were picked: on a coarse polyhedron (where any
// translation is a visible dent), a finer sphere and shared meshes.
TEST(Segmentation, RefineStaysOnTheInputSurfaceAndKeepsControlVertices) {
    std::vector<std::pair<std::string, MeshArrays>> meshes = {{"icosphere(1)", icosphere(1)},
                                                              {"sphere(4)", rotated_sphere(4)}};
    for (const char* name : {"camel.off", "fandisk.off", "lion-head.off"}) {
        MeshArrays mesh;
        if (lwr::test::load_shared_mesh(name, mesh)) meshes.push_back({name, mesh});
    }
    for (const auto& [name, mesh] : meshes) {
        SCOPED_TRACE(name);
        const LiveWire lw(mesh.V, mesh.F);
        const std::vector<int> controls = section_controls(mesh.V, mesh.F, 4, 0.6);
        const Curve curve = lw.trace(controls, true);
        const double bound = kDefaultMaxErrorFraction * bounding_box_diagonal(mesh.V);
        const SegmentResult r = segment(mesh.V, mesh.F, {curve});
        EXPECT_EQ(r.mesh.check_invariants(true), "");
        EXPECT_EQ(r.segments, 2);
        const Points V = r.mesh.points();
        const double d = hausdorff_distance(mesh.V, mesh.F, V, r.mesh.faces());
        printf("%s: refine moved %d vertices, surface %.3g of the bound\n", name.c_str(), r.moved_vertices, d / bound);
        // Each new triangle is held within kRefineErrorShare of the bound at its centroid and edge
        // midpoints; between them, and from the input's side, the distance may be a little more.
        EXPECT_LE(d, 1.5 * kRefineErrorShare * bound);
        for (int c : controls) {
            bool kept = false;
            for (Eigen::Index i = 0; i < V.rows() && !kept; ++i) kept = V.row(i) == mesh.V.row(c);
            EXPECT_TRUE(kept) << "control vertex " << c << " moved";
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Many curves: properties that must hold for every one

TEST(Segmentation, RandomPlanesOnSphere) {
    const MeshArrays s = rotated_sphere(3);
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> offset(-0.8, 0.8);
    for (int trial = 0; trial < 40; ++trial) {
        const Vec3 n = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
        const double d = offset(rng);
        const auto curves = plane_sections(s.V, s.F, n, d);
        ASSERT_EQ(curves.size(), 1u);
        for (auto method : kMethods) {
            const SegmentResult r = segment(s.V, s.F, curves, unbounded(method));
            SCOPED_TRACE("trial " + std::to_string(trial) +
                         (method == SegmentOptions::Method::Cut ? " cut" : " refine"));
            ASSERT_EQ(r.mesh.check_invariants(true), "");
            EXPECT_EQ(r.segments, 2);
            EXPECT_EQ(r.gaps, 0);
            expect_split_by_plane(r.mesh, n, d);
            EXPECT_LT(boundary_deviation(r.mesh, curves), 0.5 * mean_edge_length(r.mesh));
            if (method == SegmentOptions::Method::Refine) {
                EXPECT_EQ(new_small_angle_faces(s, r.mesh, 20.0, true), 0);
                // Within the default bound the surface stays put, and the boundary still runs
                // along the curve (following existing edges where moving them would dent it).
                const SegmentResult held = segment(s.V, s.F, curves, with(method));
                ASSERT_EQ(held.mesh.check_invariants(true), "");
                EXPECT_EQ(held.segments, 2);
                EXPECT_EQ(held.gaps, 0);
                EXPECT_LT(boundary_deviation(held.mesh, curves), 0.5 * mean_edge_length(held.mesh));
                EXPECT_LE(hausdorff_distance(s.V, s.F, held.mesh.points(), held.mesh.faces()),
                          2.5 * kRefineErrorShare * kDefaultMaxErrorFraction * bounding_box_diagonal(s.V));
            }
        }
    }
}

TEST(Segmentation, RandomTracedCurvesOnNeedleMeshes) {
    for (const char* name : {"camel.off", "mannequin-devil.off", "lion-head.off"}) {
        MeshArrays mesh;
        if (!lwr::test::load_shared_mesh(name, mesh)) continue;
        const LiveWire lw(mesh.V, mesh.F);
        std::mt19937 rng(11);
        std::uniform_int_distribution<int> vertex(0, static_cast<int>(mesh.V.rows()) - 1);
        std::vector<Curve> curves;
        for (int k = 0; k < 3; ++k) {
            // A short loop: three vertices near a random one.
            const Vec3 c = mesh.V.row(vertex(rng));
            const double r = 0.05 * bounding_box_diagonal(mesh.V);
            std::vector<int> controls;
            for (int j = 0; j < 3; ++j)
                controls.push_back(nearest_vertex(mesh.V, c + r * Vec3(std::cos(2.1 * j), std::sin(2.1 * j), 0.3 * j)));
            if (controls[0] == controls[1] || controls[1] == controls[2] || controls[0] == controls[2]) continue;
            try {
                curves.push_back(lw.trace(controls, true));
            } catch (const std::invalid_argument&) {
                // disconnected controls: not this test's concern
            }
            // An open curve elsewhere (curves that share a stretch are a known weakness of Refine).
            const Vec3 q = mesh.V.row(vertex(rng));
            const int a = nearest_vertex(mesh.V, q),
                      b = nearest_vertex(mesh.V, q + 2 * r * Vec3(1, 0.5, 0.2).normalized());
            if (a != b) curves.push_back(lw.trace({a, b}, false));
        }
        const auto results = segment_both_ways(mesh, curves, name);
        for (size_t i = 0; i < results.size(); ++i) {
            const SegmentResult& r = results[i];
            EXPECT_GE(r.segments, 1);
            printf("%s %s: %zu curves, %d segments, %d vertices added, %d moved, %d new small-angle faces\n", name,
                   kMethods[i] == SegmentOptions::Method::Cut ? "cut" : "refine", curves.size(), r.segments,
                   r.added_vertices, r.moved_vertices, r.small_angle_faces);
        }
    }
}
