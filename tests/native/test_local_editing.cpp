// Phase 2's internal pieces on their own: the error bound, the local editor's constraints and
// moves, and the quality optimisation.
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "mesh/primitives.h"
#include "remeshing/quality_optimization.h"
#include "remeshing/remeshing.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

using namespace lwr;

namespace {

//! An icosphere with its vertices jittered along the sphere: uneven triangles, some bad.
MeshArrays jittered_sphere(int level, double amount) {
    MeshArrays s = icosphere(level);
    for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
        const Vec3 p = s.V.row(i).transpose();
        const Vec3 t1 = p.unitOrthogonal(), t2 = p.cross(t1).normalized();
        const double a = amount * std::sin(12.9898 * i), b = amount * std::cos(78.233 * i);
        s.V.row(i) = (p + a * t1 + b * t2).normalized().transpose();
    }
    return s;
}

int faces_out_of_range(const SurfaceMesh& mesh, double theta, double max_angle) {
    int n = 0;
    for (int f = 0; f < mesh.faces_size(); ++f) {
        if (mesh.is_deleted_face(f)) continue;
        const auto t = mesh.face_vertices(f);
        const AngleRange r = triangle_angle_range(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]));
        n += r.min < theta || r.max > max_angle;
    }
    return n;
}

//! The triangles of v's faces with v moved to p (a relocation's candidate).
std::vector<Tri> ring_with(const SurfaceMesh& m, int v, const std::vector<int>& faces, const Vec3& p) {
    std::vector<Tri> tris;
    for (int f : faces) {
        auto t = m.face_vertices(f);
        std::array<Vec3, 3> q;
        for (int k = 0; k < 3; ++k) q[k] = t[k] == v ? p : m.position(t[k]);
        tris.push_back({q[0], q[1], q[2], m.face_normal(f)});
    }
    return tris;
}

}  // namespace

TEST(ErrorBound, AcceptsTheMeshAsItIsAndRejectsAVertexPulledOff) {
    const MeshArrays s = icosphere(2);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    const double max_error = 0.01;
    ErrorBound bound(mesh, reference, max_error, Points());
    const int v = 0;
    std::vector<int> faces;
    mesh.for_each_face_of_vertex(v, [&](int f) { faces.push_back(f); });
    auto ring_at = [&](const Vec3& p) { return ring_with(mesh, v, faces, p); };
    const Vec3 p = mesh.position(v);
    EXPECT_TRUE(bound.within_error(ring_at(p), {p}, faces));
    const Vec3 out = 1.1 * p;  // 0.1 off the unit sphere: ten times the bound
    EXPECT_FALSE(bound.within_error(ring_at(out), {out}, faces));
    // A point off by 0.6 of the bound passes the full bound and fails at half of it.
    const Vec3 near = (1 + 0.6 * max_error) * p;
    EXPECT_TRUE(bound.near_reference(near));
    bound.set_fraction(0.5);
    EXPECT_FALSE(bound.near_reference(near));
    EXPECT_DOUBLE_EQ(bound.limit_sq(), 0.25 * max_error * max_error);
}

// Setting the bound up projects a sample per face and vertex onto the reference: seconds on a
// remesh of 100k faces, during which a cancel must be seen.
TEST(LocalEditor, ReportsProgressAndHonoursACancelWhileTheBoundIsSetUp) {
    const MeshArrays s = icosphere(5);  // 20480 faces, 10242 vertices: several blocks of samples
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    int calls = 0;
    {
        LocalEditor editor(mesh, reference, 30, 120, 0.01, Points(), [&](double) { return ++calls, true; });
    }
    EXPECT_GE(calls, 5);
    EXPECT_THROW(LocalEditor(mesh, reference, 30, 120, 0.01, Points(), [](double) { return false; }), Cancelled);
    EXPECT_TRUE(mesh.property_names(Element::Face).empty());  // the cancelled editor left nothing behind
}

TEST(LocalEditor, LocksFeaturesAndLabelsConstrainTheMoves) {
    const MeshArrays s = icosphere(2);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    // A feature loop would need a path; two feature edges meeting at one vertex are enough.
    const int v = 0;
    std::vector<int> out;
    mesh.for_each_outgoing(v, [&](int h) { out.push_back(h); });
    ASSERT_GE(out.size(), 4u);
    mesh.set_feature(SurfaceMesh::edge(out[0]), true);
    mesh.set_feature(SurfaceMesh::edge(out[2]), true);
    const int locked = mesh.to_vertex(out[1]);
    mesh.set_locked(locked, true);
    // Faces on either side of the third outgoing edge get different labels.
    const int h = out[3];
    mesh.set_label(mesh.face(h), 7);
    LocalEditor editor(mesh, reference, 30, 120, 0.01, Points(), Progress());
    EXPECT_EQ(editor.freedom(v), Freedom::Slide);
    EXPECT_EQ(editor.freedom(locked), Freedom::Fixed);
    EXPECT_EQ(editor.freedom(mesh.to_vertex(out[3])), Freedom::Free);
    EXPECT_FALSE(editor.flippable(SurfaceMesh::edge(out[0])));  // a feature
    EXPECT_FALSE(editor.flippable(SurfaceMesh::edge(h)));       // between labels
    EXPECT_FALSE(editor.relocate(locked, Objective::Angle));
    EXPECT_EQ(mesh.position(locked), Vec3(s.V.row(locked).transpose()));
    // A face's score is its smallest angle when no angle is too wide.
    const int f = mesh.face(out[4 % out.size()]);
    const auto t = mesh.face_vertices(f);
    EXPECT_DOUBLE_EQ(editor.face_score(f),
                     triangle_min_angle(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2])));
}

TEST(QualityOptimization, RaisesSummedQualityAddingNoBadFaceWithinTheBound) {
    const MeshArrays s = jittered_sphere(3, 0.03);
    const AabbTree reference(s.V, s.F);
    const double theta = 30, max_angle = 112.5, max_error = 0.002 * bounding_box_diagonal(s.V);
    double q_sum[2] = {0, 0};
    for (int sweeps : {0, 3}) {
        SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
        const int bad_before = faces_out_of_range(mesh, theta, max_angle);
        LocalEditor editor(mesh, reference, theta, max_angle, max_error, Points(), Progress());
        double before = 0;
        for (int f = 0; f < mesh.faces_size(); ++f) before += editor.face_quality(f);
        QualityOptimizationOptions options;
        options.sweeps = sweeps;
        const QualityOptimizationReport r = optimize_quality(editor, options);
        EXPECT_EQ(mesh.check_invariants(), "");
        EXPECT_EQ(r.sweep_moves > 0, sweeps > 0);
        if (sweeps == 0) {
            EXPECT_EQ(r.worst_moves, 0);
        }
        // No move makes a face with an angle out of range (the ones there were may be lifted).
        EXPECT_LE(faces_out_of_range(mesh, theta, max_angle), bad_before);
        double after = 0;
        for (int f = 0; f < mesh.faces_size(); ++f) after += editor.face_quality(f);
        if (sweeps == 0) {
            EXPECT_EQ(after, before);
        }
        q_sum[sweeps > 0] = after;
        EXPECT_LE(hausdorff_distance(s.V, s.F, mesh.points(), mesh.faces()), 1.5 * max_error);
        std::printf("[jittered icosphere] %d sweeps: %d + %d moves, summed Q %.3f -> %.3f\n", sweeps, r.sweep_moves,
                    r.worst_moves, before, after);
    }
    EXPECT_GT(q_sum[1], q_sum[0]);
}

TEST(LocalEditor, AFoldedCandidateScoresBelowEveryWideTriangle) {
    const MeshArrays s = icosphere(1);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    LocalEditor editor(mesh, reference, 30, 112.5, 0.01, Points(), Progress());
    // A valid sliver 178 degrees wide scores 30 - (178 - 112.5) = -35.5.
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.5, 0.5 * std::tan(1.0 * M_PI / 180), 0);
    const double wide = editor.angle_score(a, b, c);
    EXPECT_LT(wide, -30);
    const Vec3 n(0, 0, 1);
    EXPECT_DOUBLE_EQ(editor.candidate_score({{a, b, c, n}}), wide);
    // The same triangle turned over, and a degenerate one, must rank below it: a repair move
    // that makes either from a wide face would otherwise count as a gain.
    EXPECT_LT(editor.candidate_score({{a, c, b, n}}), wide);
    EXPECT_LT(editor.candidate_score({{a, b, 0.5 * (a + b), n}}), wide);
}

TEST(ErrorBound, BeyondTheBoundAMoveMayGoNoFartherThanThePatchItReplaces) {
    // The reference is the unit square at z = 0; the mesh floats 3 bounds above it, as phase 1
    // may leave a patch. Moves within that plane keep the error as it is and are allowed; a move
    // farther away is not, nor (on a mesh within the bound) one that leaves the bound.
    const MeshArrays s = grid(6, 6);
    const double max_error = 0.01, lift = 3 * max_error;
    const AabbTree reference(s.V, s.F);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    SurfaceMesh flat = SurfaceMesh::from_arrays(s.V, s.F);
    for (int v = 0; v < mesh.vertices_size(); ++v) mesh.set_position(v, mesh.position(v) + Vec3(0, 0, lift));
    int v = 0;
    while (mesh.is_border_vertex(v)) ++v;
    std::vector<int> faces;  // v's, the same in both meshes
    mesh.for_each_face_of_vertex(v, [&](int f) { faces.push_back(f); });
    auto ring_at = [&](const SurfaceMesh& m, const Vec3& p) { return ring_with(m, v, faces, p); };
    const ErrorBound lifted(mesh, reference, max_error, Points());
    const Vec3 sideways = mesh.position(v) + Vec3(0.02, 0.01, 0);
    EXPECT_TRUE(lifted.within_error(ring_at(mesh, sideways), {sideways}, faces));
    const Vec3 higher = mesh.position(v) + Vec3(0, 0, max_error);
    EXPECT_FALSE(lifted.within_error(ring_at(mesh, higher), {higher}, faces));
    const ErrorBound within(flat, reference, max_error, Points());
    const Vec3 off = flat.position(v) + Vec3(0, 0, 2 * max_error);
    EXPECT_FALSE(within.within_error(ring_at(flat, off), {off}, faces));
    const Vec3 along = flat.position(v) + Vec3(0.02, 0.01, 0);
    EXPECT_TRUE(within.within_error(ring_at(flat, along), {along}, faces));
}

TEST(ErrorBound, ASampleBeyondThePassBoundMayDriftALittleButNotPastTheBound) {
    // The reference is the unit square at z = 0 and the mesh lies on it; one reference point
    // 0.8 bounds above a vertex stands for the reference's bend that the faces cut at their
    // scale. Under a pass bound of 0.7 it starts beyond the pass's bound: held to its start
    // distance, a move that takes it a hair farther is refused; with the quality pass's drift it
    // is allowed, while one that takes it beyond max_error is not.
    const MeshArrays s = grid(6, 6);
    const double max_error = 0.01;
    const AabbTree reference(s.V, s.F);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    int v = 0;
    while (mesh.is_border_vertex(v)) ++v;
    std::vector<int> faces;
    mesh.for_each_face_of_vertex(v, [&](int f) { faces.push_back(f); });
    auto ring_at = [&](const Vec3& p) { return ring_with(mesh, v, faces, p); };
    Points bend(1, 3);
    bend.row(0) = (mesh.position(v) + Vec3(0, 0, 0.8 * max_error)).transpose();
    ErrorBound bound(mesh, reference, max_error, bend);
    bound.set_fraction(0.7);
    bound.set_patch_allowance(false);
    const Vec3 hair = mesh.position(v) - Vec3(0, 0, 0.02 * max_error);
    const Vec3 deep = mesh.position(v) - Vec3(0, 0, 0.3 * max_error);
    EXPECT_FALSE(bound.within_error(ring_at(hair), {hair}, faces));
    bound.set_drift(kQualityDrift);
    EXPECT_TRUE(bound.within_error(ring_at(hair), {hair}, faces));
    EXPECT_FALSE(bound.within_error(ring_at(deep), {deep}, faces));
}

TEST(QualityOptimization, SkippingUnchangedFacesChangesNothing) {
    // The worst-first pass tries a face that failed again only when a move came within two rings
    // of it: the result must be that of trying every face in every round, with some skipped.
    const MeshArrays s = jittered_sphere(3, 0.15);
    const AabbTree reference(s.V, s.F);
    const double max_error = 0.01 * bounding_box_diagonal(s.V);
    Points points[2];
    Faces faces[2];
    int skipped[2] = {0, 0};
    for (int skip : {0, 1}) {
        SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
        LocalEditor editor(mesh, reference, 30, 112.5, max_error, Points(), Progress());
        QualityOptimizationOptions options;
        options.sweeps = 1;
        options.skip_unchanged = skip;
        const QualityOptimizationReport r = optimize_quality(editor, options);
        skipped[skip] = r.worst_skipped;
        points[skip] = mesh.points();
        faces[skip] = mesh.faces();
        std::printf("[jittered icosphere] skip %d: %d + %d moves, %d skipped\n", skip, r.sweep_moves, r.worst_moves,
                    r.worst_skipped);
    }
    EXPECT_EQ(skipped[0], 0);
    EXPECT_GT(skipped[1], 0);
    EXPECT_TRUE(points[0] == points[1]);
    EXPECT_TRUE(faces[0] == faces[1]);
}

TEST(QualityOptimization, LiftsTheSmallestQualityNextToPinnedVertices) {
    // A jittered sphere with every third vertex pinned: the worst faces left by the worst-first
    // pass sit at pinned or balanced corners, where no relocation keeps the summed Q of the ring
    // (Q_min 0.571 without the lift of the smallest Q). That lift may give a little of the sum
    // for it, and the sweeps after it win the sum back.
    const MeshArrays s = jittered_sphere(3, 0.03);
    const AabbTree reference(s.V, s.F);
    const double theta = 30, max_angle = 112.5, max_error = 0.002 * bounding_box_diagonal(s.V);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const int pin_every = 3;
    for (int v = 0; v < mesh.vertices_size(); v += pin_every) mesh.set_locked(v, true);
    const Points start = mesh.points();
    LocalEditor editor(mesh, reference, theta, max_angle, max_error, Points(), Progress());
    const int bad_before = faces_out_of_range(mesh, theta, max_angle);
    const QualityOptimizationReport r = optimize_quality(editor);
    EXPECT_EQ(mesh.check_invariants(), "");
    double q_min = 1, q_sum = 0;
    for (int f = 0; f < mesh.faces_size(); ++f) {
        q_min = std::min(q_min, editor.face_quality(f));
        q_sum += editor.face_quality(f);
    }
    for (int v = 0; v < mesh.vertices_size(); v += pin_every) EXPECT_TRUE(mesh.position(v) == start.row(v).transpose());
    EXPECT_GT(q_min, 0.6);
    EXPECT_GT(q_sum / mesh.n_faces(), 0.905);  // 0.9060 either way
    EXPECT_LE(faces_out_of_range(mesh, theta, max_angle), bad_before);
    EXPECT_LE(hausdorff_distance(s.V, s.F, mesh.points(), mesh.faces()), 1.5 * max_error);
    std::printf("[pinned jittered icosphere] %d + %d moves, Q_min %.4f, Q_avg %.4f\n", r.sweep_moves, r.worst_moves,
                q_min, q_sum / mesh.n_faces());
}

TEST(QualityOptimization, LeavesFewMovesToTheRingCentreThatGainAfterThePolish) {
    // The polish moves vertices off the ring centres where the sweeps ended, and that opens moves
    // of their neighbours to their ring centres that raise the summed Q: after the pass few may
    // be left that keep every angle in range, no face below the mesh's Q_min nor above its
    // largest angle (some are refused by the error bound). Without sweeps after the polish:
    // 586 such vertices of 4772 on this remeshed torus, Q_avg 0.90703.
    const MeshArrays s = torus(1, 0.35, 64, 24);
    const AabbTree reference(s.V, s.F);
    const double theta = 30, max_angle = 112.5, max_error = 0.005 * bounding_box_diagonal(s.V);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    RemeshOptions rar;
    rar.target_edge_length = 0.08;
    remesh(mesh, rar);
    LocalEditor editor(mesh, reference, theta, max_angle, max_error, Points(), Progress());
    const QualityOptimizationReport r = optimize_quality(editor);
    EXPECT_EQ(mesh.check_invariants(), "");
    double q_min = 1, q_sum = 0, widest = 0;
    for (int f = 0; f < mesh.faces_size(); ++f) {
        const auto t = mesh.face_vertices(f);
        q_min = std::min(q_min, editor.face_quality(f));
        q_sum += editor.face_quality(f);
        widest =
            std::max(widest, triangle_angle_range(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2])).max);
    }
    int gaining = 0;
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        if (editor.freedom(v) != Freedom::Free) continue;
        std::vector<int> faces;
        mesh.for_each_face_of_vertex(v, [&](int f) { faces.push_back(f); });
        const std::vector<Tri> tris = ring_with(mesh, v, faces, editor.laplacian_centre(v));
        if (!(summed_quality(tris) >= editor.summed_face_quality(faces) + kMinQualityGain) ||
            min_quality(tris) < q_min || !editor.candidates_reach(tris, theta))
            continue;
        bool narrow = true;
        for (const Tri& t : tris) narrow = narrow && triangle_angle_range(t.a, t.b, t.c).max <= widest;
        gaining += narrow;
    }
    const double q_avg = q_sum / mesh.n_faces();
    std::printf("[remeshed torus] %d vertices, %d + %d moves, Q_min %.4f, Q_avg %.5f, %d gaining centres left\n",
                mesh.n_vertices(), r.sweep_moves, r.worst_moves, q_min, q_avg, gaining);
    EXPECT_LT(gaining, 0.1 * mesh.n_vertices());
    EXPECT_GT(q_avg, 0.9074);
    EXPECT_LE(hausdorff_distance(s.V, s.F, mesh.points(), mesh.faces()), 1.5 * max_error);
}

TEST(QualityOptimization, LiftsTheSmallestAngleWhereTheWorstQualityIsElsewhere) {
    // The lifts of Q raise theta_min only where the face with the smallest angle is the worst in
    // Q too; lift_angle() raises it on its own, neither Q_min nor theta_max lowered. Without it
    // this adaptive torus ends at theta_min 34.80 with Q_min 0.6250 and theta_max 100.63.
    const MeshArrays s = torus(1, 0.25, 64, 24);
    const AabbTree reference(s.V, s.F);
    const double theta = 30, max_angle = 112.5, max_error = 0.005 * bounding_box_diagonal(s.V);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    RemeshOptions rar;
    rar.mode = RemeshOptions::Mode::Adaptive;
    remesh(mesh, rar);
    LocalEditor editor(mesh, reference, theta, max_angle, max_error, Points(), Progress());
    optimize_quality(editor);
    EXPECT_EQ(mesh.check_invariants(), "");
    double q_min = 1, smallest = 180, widest = 0;
    for (int f = 0; f < mesh.faces_size(); ++f) {
        const auto t = mesh.face_vertices(f);
        const AngleRange a = triangle_angle_range(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]));
        q_min = std::min(q_min, editor.face_quality(f));
        smallest = std::min(smallest, a.min);
        widest = std::max(widest, a.max);
    }
    std::printf("[adaptive torus] Q_min %.4f, theta_min %.2f, theta_max %.2f\n", q_min, smallest, widest);
    EXPECT_GT(smallest, 35.5);
    EXPECT_GE(q_min, 0.6249);
    EXPECT_LE(widest, 100.64);
    EXPECT_LE(hausdorff_distance(s.V, s.F, mesh.points(), mesh.faces()), 1.5 * max_error);
}

TEST(LocalEditor, CandidatesReachAnswersAsTheScoreDoes) {
    // The dot-product test must agree with !(candidate_score() < floor) on every triangle,
    // those whose angles lie a hair from the floor or from the upper end included.
    const MeshArrays s = jittered_sphere(1, 0.03);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    const double theta = 30, max_angle = 112.5;
    LocalEditor editor(mesh, reference, theta, max_angle, 0.01, Points(), Progress());
    auto tri = [](double alpha_deg, double beta_deg, double scale) {
        // Angles alpha at a and beta at b, side ab of length scale.
        const double a = alpha_deg * M_PI / 180, b = beta_deg * M_PI / 180;
        const double t = std::sin(b) / std::sin(a + b);  // |ac| by the law of sines
        return Tri{Vec3(0, 0, 0), Vec3(scale, 0, 0), Vec3(scale * t * std::cos(a), scale * t * std::sin(a), 0),
                   Vec3(0, 0, 1)};
    };
    int checked = 0, reached = 0;
    for (double floor : {30.0, 30.0 + 1e-7, 33.3, 45.0}) {
        const double upper = std::max(max_angle, theta + max_angle - floor);
        for (double alpha : {floor, std::nextafter(floor, 0.0), std::nextafter(floor, 90.0), floor - 1e-10,
                             floor + 1e-10, floor + 1e-6, floor - 1e-6, 20.0, 50.0, 60.0})
            for (double gamma : {upper, upper - 1e-10, upper + 1e-10, upper - 1e-6, upper + 1e-6, 70.0, 90.0, 130.0}) {
                const double beta = 180 - alpha - gamma;
                if (!(beta > 0)) continue;
                for (double scale : {1e-3, 1.0, 1e3}) {
                    const std::vector<Tri> tris = {tri(alpha, beta, scale)};
                    const bool expected = !(editor.candidate_score(tris, floor) < floor);
                    EXPECT_EQ(editor.candidates_reach(tris, floor), expected)
                        << "floor " << floor << " alpha " << alpha << " gamma " << gamma << " scale " << scale;
                    ++checked, reached += expected;
                }
            }
    }
    EXPECT_GT(checked, 300);
    EXPECT_GT(reached, 30);
    EXPECT_LT(reached, checked - 30);
    // Several triangles: one below the floor, or turned over, fails them all.
    const std::vector<Tri> good = {tri(50, 60, 1), tri(60, 60, 1)}, low = {tri(50, 60, 1), tri(20, 80, 1)};
    EXPECT_TRUE(editor.candidates_reach(good, theta));
    EXPECT_FALSE(editor.candidates_reach(low, theta));
    std::vector<Tri> turned = good;
    turned[1].normal_ref = Vec3(0, 0, -1);
    EXPECT_FALSE(editor.candidates_reach(turned, theta));
}

TEST(ErrorBound, TheAnswerDoesNotDependOnTheOrderOfTheTriangles) {
    // A sample's check tries its own face's triangle first when the triangles are the faces in
    // order: reversed, rotated or with one more triangle the answers must stay the same.
    const MeshArrays s = jittered_sphere(2, 0.05);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(s.V, s.F);
    const AabbTree reference(s.V, s.F);
    const double max_error = 0.004;
    ErrorBound bound(mesh, reference, max_error, Points());
    int accepted = 0, refused = 0;
    for (int v : {0, 5, 17}) {
        std::vector<int> faces;
        mesh.for_each_face_of_vertex(v, [&](int f) { faces.push_back(f); });
        const Vec3 pv = mesh.position(v), t1 = pv.unitOrthogonal(), t2 = pv.cross(t1).normalized();
        for (double r : {0.0, 0.02, 0.05, 0.1})
            for (int k = 0; k < 8; ++k) {
                const double phi = 2 * M_PI * k / 8;
                const Vec3 p = (pv + r * (std::cos(phi) * t1 + std::sin(phi) * t2)).normalized();
                std::vector<Tri> tris;
                for (int f : faces) {
                    auto t = mesh.face_vertices(f);
                    std::array<Vec3, 3> q;
                    for (int j = 0; j < 3; ++j) q[j] = t[j] == v ? p : mesh.position(t[j]);
                    tris.push_back({q[0], q[1], q[2], mesh.face_normal(f)});
                }
                const bool answer = bound.within_error(tris, {p}, faces);
                std::vector<Tri> reversed(tris.rbegin(), tris.rend()), rotated = tris, more = tris;
                std::rotate(rotated.begin(), rotated.begin() + 1, rotated.end());
                more.push_back(tris[0]);
                EXPECT_EQ(bound.within_error(reversed, {p}, faces), answer) << v << " " << r << " " << k;
                EXPECT_EQ(bound.within_error(rotated, {p}, faces), answer) << v << " " << r << " " << k;
                EXPECT_EQ(bound.within_error(more, {p}, faces), answer) << v << " " << r << " " << k;
                ++(answer ? accepted : refused);
            }
    }
    EXPECT_GT(accepted, 3);
    EXPECT_GT(refused, 3);
}
