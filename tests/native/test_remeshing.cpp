#include "io/mesh_io.h"
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "mesh/creases.h"
#include "mesh/primitives.h"
#include "remeshing/remeshing.h"
#include "spatial/aabb_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>

using namespace lwr;

namespace {

std::string mesh_path(const std::string& name) { return std::string(LWR_MESH_DIR) + "/" + name; }

bool exists(const std::string& path) { return std::ifstream(path).good(); }

MeshArrays scaled(MeshArrays m, const Vec3& s) {
    for (int i = 0; i < m.V.rows(); ++i) m.V.row(i) = m.V.row(i).cwiseProduct(s.transpose());
    return m;
}

// Number of connected components (across shared edges) of the faces carrying `label`.
int label_components(const SurfaceMesh& m, int label) {
    std::vector<int> seen(m.faces_size(), 0);
    int components = 0;
    for (int f0 = 0; f0 < m.faces_size(); ++f0) {
        if (m.is_deleted_face(f0) || m.label(f0) != label || seen[f0]) continue;
        ++components;
        std::vector<int> stack{f0};
        seen[f0] = 1;
        while (!stack.empty()) {
            const int f = stack.back();
            stack.pop_back();
            int h = m.halfedge_of_face(f);
            for (int i = 0; i < 3; ++i, h = m.next(h)) {
                const int g = m.face(SurfaceMesh::opposite(h));
                if (g >= 0 && !seen[g] && m.label(g) == label) seen[g] = 1, stack.push_back(g);
            }
        }
    }
    return components;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double mx = 0, my = 0;
    for (size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
    double sxy = 0, sxx = 0, syy = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / std::sqrt(sxx * syy);
}

}  // namespace

TEST(Remeshing, LionHeadUniformBeatsPaperRar) {
    const std::string path = mesh_path("lion-head.off");
    if (!exists(path)) GTEST_SKIP() << path << " not present";
    const MeshArrays in = read_mesh(path);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions opt;
    opt.target_vertices = 8356;
    const RemeshReport rep = remesh(mesh, opt);
    ASSERT_EQ(mesh.check_invariants(), "");
    const Points V = mesh.points();
    const Faces F = mesh.faces();
    const QualityReport q = quality(V, F);
    const double hd = hausdorff_percent(in.V, in.F, V, F);
    std::printf(
        "lion-head RAR: %d vertices, L=%.5f, Qmin %.3f Qavg %.4f min %.2f max %.2f <30 %.3f%% "
        "ARmax %.3f reg %.1f%% Hausdorff %.3f%%, %.3f s\n",
        q.vertices, rep.target_edge_length, q.q_min, q.q_avg, q.angle_min, q.angle_max, q.small_angle_percent, q.ar_max,
        q.regular_percent, hd, rep.seconds);
    EXPECT_NEAR(q.vertices, 8356, 0.02 * 8356);
    // The paper's RAR row of Table 2 (lion head).
    EXPECT_GE(q.q_min, 0.439);
    EXPECT_GE(q.q_avg, 0.8667);
    EXPECT_GE(q.angle_min, 21.61);
    EXPECT_LE(q.angle_max, 119.87);
    EXPECT_LE(q.small_angle_percent, 0.29);
    EXPECT_LE(q.ar_max, 2.27);
    // Error control (default bound 0.2% of the diagonal) keeps the ear ridges and the mouth
    // crease; without it uniform RAR leaves about 0.59%.
    EXPECT_LE(hd, 0.5);
    EXPECT_LE(rep.measured_error, rep.max_error * 1.5);
    EXPECT_EQ(rep.iterations_done, 10);
    EXPECT_NEAR(rep.min_angle, q.angle_min, 1e-9);
}

TEST(Remeshing, AdaptiveEdgesShorterWhereCurved) {
    // Spheroid with semi-axes (1, 1, 3): max curvature 1 at the equator, 3 at the tips.
    const MeshArrays in = scaled(icosphere(5), Vec3(1, 1, 3));
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions opt;
    opt.mode = RemeshOptions::Mode::Adaptive;
    opt.tolerance = 0.002;
    opt.min_edge_length = 0.01;
    opt.max_edge_length = 0.5;
    const RemeshReport rep = remesh(mesh, opt);
    ASSERT_EQ(mesh.check_invariants(), "");
    std::vector<double> local_length, radius;
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        double sum = 0;
        int count = 0;
        mesh.for_each_outgoing(v, [&](int h) { sum += mesh.edge_length(SurfaceMesh::edge(h)), ++count; });
        // Analytic max principal curvature of the spheroid (a = 1, c = 3) at reduced latitude beta.
        const double a = 1, c = 3, sb = std::clamp(mesh.position(v).z() / c, -1.0, 1.0);
        const double w = std::sqrt(a * a * sb * sb + c * c * (1 - sb * sb));
        const double kmax = std::max(a * c / (w * w * w), c / (a * w));
        local_length.push_back(sum / count);
        radius.push_back(1.0 / kmax);
    }
    const double r = pearson(local_length, radius);
    const QualityReport q = quality(mesh.points(), mesh.faces());
    std::printf("spheroid adaptive: %d -> %d vertices, corr(length, 1/kappa) = %.3f, min angle %.2f, %.3f s\n",
                rep.input_vertices, rep.output_vertices, r, q.angle_min, rep.seconds);
    EXPECT_GT(r, 0.7);
    EXPECT_LT(rep.output_vertices, rep.input_vertices);
}

TEST(Remeshing, LockedVerticesBitIdentical) {
    const MeshArrays in = icosphere(3);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    std::vector<int> locked;
    for (int v = 0; v < in.V.rows(); v += 7) locked.push_back(v);
    for (int v : locked) mesh.set_locked(v, true);
    RemeshOptions opt;
    opt.target_edge_length = 0.3;  // coarser than the input: most vertices go
    remesh(mesh, opt);
    ASSERT_EQ(mesh.check_invariants(), "");
    // Locked vertices keep their relative order through garbage collection; find them by flag.
    std::vector<Vec3> kept;
    for (int v = 0; v < mesh.vertices_size(); ++v)
        if (mesh.is_locked(v)) kept.push_back(mesh.position(v));
    ASSERT_EQ(kept.size(), locked.size());
    for (size_t i = 0; i < locked.size(); ++i) {
        const Vec3 p = in.V.row(locked[i]).transpose();
        EXPECT_EQ(kept[i].x(), p.x());
        EXPECT_EQ(kept[i].y(), p.y());
        EXPECT_EQ(kept[i].z(), p.z());
    }
}

// Two parts of one input 1 % of their size apart (a shell inside a sphere): a remesh vertex of one
// must never land on the other, however long the edges, whose chords sag across the gap.
TEST(Remeshing, VerticesStayOnTheirOwnPart) {
    const MeshArrays sphere = icosphere(4);
    const MeshArrays shell = scaled(sphere, Vec3(0.99, 0.99, 0.99));
    const Eigen::Index n = sphere.V.rows(), nf = sphere.F.rows();
    Points V(2 * n, 3);
    Faces F(2 * nf, 3);
    V << sphere.V, shell.V;
    F << sphere.F, shell.F.rowwise().reverse().array() + static_cast<int>(n);  // facing the sphere
    const AabbTree outer(sphere.V, sphere.F), inner(shell.V, shell.F);
    for (double length : {0.6, 0.8}) {
        SCOPED_TRACE(length);
        SurfaceMesh mesh = SurfaceMesh::from_arrays(V, F);
        RemeshOptions opt;
        opt.target_edge_length = length;
        opt.max_error = INFINITY;  // no error control shortening the edges near the gap
        remesh(mesh, opt);
        ASSERT_EQ(mesh.check_invariants(), "");
        const std::vector<int> part = connected_components(mesh);
        std::map<int, double> mean_radius;
        std::map<int, int> count;
        for (int v = 0; v < mesh.vertices_size(); ++v)
            mean_radius[part[v]] += mesh.position(v).norm(), ++count[part[v]];
        ASSERT_EQ(mean_radius.size(), 2u);
        int strays = 0;
        for (int v = 0; v < mesh.vertices_size(); ++v) {
            const bool on_inner = mean_radius[part[v]] / count[part[v]] < 0.995;
            const double own = (on_inner ? inner : outer).closest_point(mesh.position(v)).sq_distance;
            const double other = (on_inner ? outer : inner).closest_point(mesh.position(v)).sq_distance;
            strays += !(own < other);
        }
        EXPECT_EQ(strays, 0);
    }
}

TEST(Remeshing, DropsLooseVertices) {
    MeshArrays in = icosphere(2);
    const int n = static_cast<int>(in.V.rows());
    in.V.conservativeResize(n + 2, 3);
    in.V.row(n) << 5, 5, 5;  // far away: a kept loose vertex would also skew the diagonal
    in.V.row(n + 1) << 0, 0, 0;
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    const RemeshReport report = remesh(mesh, RemeshOptions{});
    ASSERT_EQ(mesh.check_invariants(), "");
    EXPECT_EQ(report.input_vertices, n);
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        EXPECT_FALSE(mesh.is_isolated(v)) << v;
        EXPECT_LT(mesh.position(v).norm(), 1.01) << v;
    }
}

TEST(Remeshing, LabelBoundaryStaysOnItsPlane) {
    // Torus whose faces above z = 0 carry label 1: the label boundary is the two rings at z = 0.
    const MeshArrays in = torus(1.0, 0.4, 48, 24);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    Labels labels(in.F.rows());
    for (int f = 0; f < in.F.rows(); ++f)
        labels[f] = (in.V(in.F(f, 0), 2) + in.V(in.F(f, 1), 2) + in.V(in.F(f, 2), 2)) > 0 ? 1 : 0;
    mesh.set_labels(labels);
    for (auto mode : {RemeshOptions::Mode::Uniform, RemeshOptions::Mode::Adaptive}) {
        SurfaceMesh m = mesh;
        RemeshOptions opt;
        opt.mode = mode;
        opt.target_edge_length = 0.08;
        remesh(m, opt);
        ASSERT_EQ(m.check_invariants(true), "");
        int boundary = 0;
        for (int e = 0; e < m.edges_size(); ++e) {
            if (m.label(m.face(2 * e)) == m.label(m.face(2 * e + 1))) continue;
            ++boundary;
            EXPECT_TRUE(m.is_feature(e));
            EXPECT_NEAR(m.position(m.to_vertex(2 * e)).z(), 0.0, 1e-9);
        }
        EXPECT_GT(boundary, 0);
        EXPECT_EQ(label_components(m, 0), 1);
        EXPECT_EQ(label_components(m, 1), 1);
    }
}

TEST(Remeshing, BorderKeepsItsShape) {
    // Border vertices must stay on the input border polyline (the two circles of a cylinder,
    // the square of a grid), whether the remesh refines or coarsens.
    for (const MeshArrays& in : {cylinder(1.0, 2.0, 40, 20), grid(30, 30)}) {
        SurfaceMesh input = SurfaceMesh::from_arrays(in.V, in.F);
        Faces segments(0, 3);
        for (int e = 0; e < input.edges_size(); ++e)
            if (input.is_border_edge(e)) {
                segments.conservativeResize(segments.rows() + 1, 3);
                segments.row(segments.rows() - 1) << input.to_vertex(2 * e), input.to_vertex(2 * e + 1),
                    input.to_vertex(2 * e + 1);
            }
        const AabbTree border(in.V, segments);
        for (double length : {0.04, 0.25}) {
            SurfaceMesh m = input;
            RemeshOptions opt;
            opt.target_edge_length = length;
            remesh(m, opt);
            ASSERT_EQ(m.check_invariants(), "");
            int on_border = 0;
            for (int v = 0; v < m.vertices_size(); ++v) {
                if (!m.is_border_vertex(v)) continue;
                ++on_border;
                EXPECT_LT(border.closest_point(m.position(v)).sq_distance, 1e-18) << "vertex " << v;
            }
            EXPECT_GT(on_border, 0);
        }
    }
}

// A CAD-style tube: one row of wall triangles, each 3 long and 0.1 wide. The splits of the first
// iterations leave needles beside edges they have not shortened yet; their short sides must
// collapse (refusing every collapse that lengthens a too long edge at all left RAR's smallest
// angle at 17.7 degrees).
TEST(Remeshing, NeedlesBesideLongEdgesCollapse) {
    const MeshArrays in = cylinder(1.0, 3.0, 64, 1);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions opt;
    opt.feature_angle_deg = kDefaultCreaseAngleDeg;
    const RemeshReport r = remesh(mesh, opt);
    EXPECT_GT(r.min_angle, 25.0);
    // The wall's folds are coarse bends: the bound takes about 2900 faces; needles left to pile
    // up would take many more.
    EXPECT_LT(mesh.n_faces(), 4000);
    EXPECT_LE(r.measured_error, r.max_error);
}

TEST(Remeshing, CornerVerticesAreWhereLinesMeetOrTurn) {
    // A square's border turns at its 4 corners; a box's creases are sharp edges, no lines of
    // their own; a sphere has no corners (cone points off every line are none).
    const MeshArrays square = grid(10, 10), cube = box(4), sphere = icosphere(2);
    EXPECT_EQ(corner_vertices(SurfaceMesh::from_arrays(square.V, square.F)).size(), 4u);
    EXPECT_EQ(corner_vertices(SurfaceMesh::from_arrays(cube.V, cube.F)).size(), 0u);
    EXPECT_EQ(corner_vertices(SurfaceMesh::from_arrays(sphere.V, sphere.F)).size(), 0u);
    // A label boundary is a line: a square patch of the grid labelled 1 has 4 corners.
    SurfaceMesh labelled = SurfaceMesh::from_arrays(square.V, square.F);
    for (int f = 0; f < labelled.faces_size(); ++f) {
        Vec3 c = Vec3::Zero();
        for (int v : labelled.face_vertices(f)) c += labelled.position(v) / 3;
        labelled.set_label(f, c.x() > 0.3 && c.x() < 0.7 && c.y() > 0.3 && c.y() < 0.7);
    }
    EXPECT_EQ(corner_vertices(labelled).size(), 8u);
}

TEST(Remeshing, CornersStayWhereTheyAre) {
    // Sliding a corner along its line would cut the turn off: the square's corners and the box's
    // (where three creases meet) are vertices of the result, coarser or finer, and no lock is
    // left behind.
    struct Case {
        MeshArrays mesh;
        double feature_angle;
        std::vector<Vec3> corners;
    };
    std::vector<Vec3> square, cube;
    for (double x : {0.0, 1.0})
        for (double y : {0.0, 1.0}) square.emplace_back(x, y, 0.0);
    for (double x : {-1.0, 1.0})
        for (double y : {-1.0, 1.0})
            for (double z : {-1.0, 1.0}) cube.emplace_back(x, y, z);
    for (const Case& c : {Case{grid(30, 30), 0.0, square}, Case{box(6), 60.0, cube}}) {
        const SurfaceMesh input = SurfaceMesh::from_arrays(c.mesh.V, c.mesh.F);
        for (double length : {0.05, 0.4}) {
            SurfaceMesh m = input;
            RemeshOptions opt;
            opt.target_edge_length = length;
            opt.feature_angle_deg = c.feature_angle;
            remesh(m, opt);
            ASSERT_EQ(m.check_invariants(), "");
            for (const Vec3& p : c.corners) {
                bool found = false;
                for (int v = 0; v < m.vertices_size() && !found; ++v)
                    found = !m.is_deleted_vertex(v) && m.position(v) == p;
                EXPECT_TRUE(found) << "corner (" << p.transpose() << ") lost at length " << length;
            }
            for (int v = 0; v < m.vertices_size(); ++v) EXPECT_FALSE(m.is_locked(v)) << "vertex " << v;
        }
    }
}

TEST(Remeshing, CancelLeavesMeshUntouched) {
    const MeshArrays in = icosphere(3);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions opt;
    int calls = 0;
    opt.progress = [&](double) { return ++calls < 3; };
    EXPECT_THROW(remesh(mesh, opt), Cancelled);
    EXPECT_EQ(mesh.n_vertices(), in.V.rows());
    EXPECT_TRUE(mesh.points() == in.V);
}

TEST(Remeshing, InPlaceMatchesRemesh) {
    const MeshArrays in = icosphere(3);
    SurfaceMesh a = SurfaceMesh::from_arrays(in.V, in.F), b = a;
    RemeshOptions opt;
    opt.target_edge_length = 0.2;
    const RemeshReport ra = remesh(a, opt), rb = remesh_in_place(b, opt);
    ASSERT_EQ(b.check_invariants(), "");
    EXPECT_GT(rb.iterations_done, 0);
    EXPECT_EQ(ra.output_vertices, rb.output_vertices);
    EXPECT_TRUE(a.points() == b.points());
    EXPECT_TRUE(a.faces() == b.faces());
    EXPECT_THROW(remesh_in_place(b,
                                 [] {
                                     RemeshOptions o;
                                     o.iterations = 0;
                                     return o;
                                 }()),
                 std::invalid_argument);
}

TEST(Remeshing, InvalidOptionsThrow) {
    const MeshArrays in = icosphere(1);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    auto with = [](std::function<void(RemeshOptions&)> set) {
        RemeshOptions o;
        set(o);
        return o;
    };
    EXPECT_THROW(remesh(mesh, with([](RemeshOptions& o) { o.iterations = 0; })), std::invalid_argument);
    EXPECT_THROW(remesh(mesh, with([](RemeshOptions& o) { o.max_error = -1; })), std::invalid_argument);
    EXPECT_THROW(remesh(mesh, with([](RemeshOptions& o) { o.target_edge_length = -1; })), std::invalid_argument);
    EXPECT_THROW(remesh(mesh, with([](RemeshOptions& o) { o.target_edge_length = 1e-6; })), std::invalid_argument);
    EXPECT_THROW(remesh(mesh, with([](RemeshOptions& o) {
                            o.mode = RemeshOptions::Mode::Adaptive;
                            o.min_edge_length = 2, o.max_edge_length = 1;
                        })),
                 std::invalid_argument);
    SurfaceMesh empty;
    EXPECT_THROW(remesh(empty, RemeshOptions()), std::invalid_argument);
}

TEST(Remeshing, VertexCountYieldsToTheErrorBoundOnlyWhereItMustBe) {
    // A smooth sphere keeps the requested count.
    const MeshArrays sphere = icosphere(4);
    SurfaceMesh smooth = SurfaceMesh::from_arrays(sphere.V, sphere.F);
    RemeshOptions o;
    o.target_vertices = static_cast<int>(sphere.V.rows());
    const RemeshReport rs = remesh(smooth, o);
    EXPECT_EQ(rs.vertex_goal, o.target_vertices);
    EXPECT_NEAR(rs.output_vertices, o.target_vertices, 0.05 * o.target_vertices);

    // elephant (2775 v, sharp dihedral angles everywhere) cannot be followed within the bound
    // at its own count: the count grows and the error falls.
    const std::string path = mesh_path("elephant.off");
    if (!exists(path)) GTEST_SKIP() << path << " not present";
    const MeshArrays in = read_mesh(path);
    o.target_vertices = static_cast<int>(in.V.rows());
    SurfaceMesh grown = SurfaceMesh::from_arrays(in.V, in.F);
    const RemeshReport rg = remesh(grown, o);
    EXPECT_EQ(grown.check_invariants(), "");
    EXPECT_GT(rg.vertex_goal, 2 * o.target_vertices);
    EXPECT_NEAR(rg.output_vertices, rg.vertex_goal, 0.1 * rg.vertex_goal);
    EXPECT_LE(hausdorff_percent(in.V, in.F, grown.points(), grown.faces()), 0.3);
}

namespace {

// A regular octahedron: six cone points (angle defect 120 degrees) joined by edges bent by 70.5
// degrees, below the default crease angle: a coarse polyhedron no crease rule keeps.
MeshArrays octahedron() {
    MeshArrays m;
    m.V.resize(6, 3);
    m.V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
    m.F.resize(8, 3);
    m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
    return m;
}

}  // namespace

TEST(Remeshing, ConeVerticesAreLargeAngleDefects) {
    const MeshArrays oct = octahedron(), cube = box(4), sphere = icosphere(2), square = grid(10, 10);
    EXPECT_EQ(cone_vertices(SurfaceMesh::from_arrays(oct.V, oct.F)).size(), 6u);
    EXPECT_EQ(cone_vertices(SurfaceMesh::from_arrays(cube.V, cube.F)).size(), 8u);
    EXPECT_EQ(cone_vertices(SurfaceMesh::from_arrays(sphere.V, sphere.F)).size(), 0u);
    EXPECT_EQ(cone_vertices(SurfaceMesh::from_arrays(square.V, square.F)).size(), 0u);  // borders are no cones
}

TEST(Remeshing, CutConePointsArePinned) {
    // Shorter edges than the octahedron's do not bring the remesh onto its tips (no vertex lands
    // there by chance): where the error control finds a tip cut by more than its target, it pins
    // it, so at lengths that cut deeply each tip is a vertex of the result; at a length that
    // follows the bends the distance to the input stays within the bound (at the longer ones
    // the chords across the bent edges are what is left). No lock is left behind.
    const MeshArrays in = octahedron();
    for (double length : {0.1, 0.25, 0.4}) {
        SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
        RemeshOptions opt;
        opt.target_edge_length = length;
        const RemeshReport r = remesh(m, opt);
        ASSERT_EQ(m.check_invariants(), "");
        if (length > 0.2) {
            EXPECT_EQ(r.corners, 6) << "length " << length;
            for (int i = 0; i < 6; ++i) {
                double nearest = 1e9;
                for (int v = 0; v < m.vertices_size(); ++v)
                    if (!m.is_deleted_vertex(v))
                        nearest = std::min(nearest, (m.position(v) - in.V.row(i).transpose()).norm());
                EXPECT_LT(nearest, 1e-12) << "tip " << i << " cut at length " << length;
            }
        }
        if (length < 0.2) {
            EXPECT_LE(hausdorff_percent(in.V, in.F, m.points(), m.faces()), 0.2);
        }
        for (int v = 0; v < m.vertices_size(); ++v) EXPECT_FALSE(m.is_locked(v)) << "vertex " << v;
    }
}
