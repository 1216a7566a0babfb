#include "remeshing/segment_remeshing.h"

#include "measures/quality.h"
#include "mesh/creases.h"
#include "mesh/repair.h"
#include "remeshing/error_bound.h"
#include "spatial/aabb_tree.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <tuple>

namespace lwr {

namespace {

using Key = std::tuple<double, double, double>;
Key key_of(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

//! Unlocks every vertex whose position is not among \p keep.
void unlock_all_but(SurfaceMesh& mesh, const std::set<Key>& keep) {
    for (int v = 0; v < mesh.vertices_size(); ++v)
        if (!mesh.is_deleted_vertex(v) && mesh.is_locked(v) && !keep.count(key_of(mesh.position(v))))
            mesh.set_locked(v, false);
}

}  // namespace

SegmentRemeshReport segment_remesh(SurfaceMesh& mesh, const RemeshOptions& rar, const SmallAngleOptions& angles,
                                   const MeshArrays* reference_surface) {
    if (mesh.n_faces() == 0) throw std::invalid_argument("segment_remesh: the mesh has no faces");
    if (reference_surface) {
        const MeshArrays& r = *reference_surface;
        if (r.F.rows() == 0) throw std::invalid_argument("segment_remesh: the reference has no faces");
        if (r.F.size() > 0 && (r.F.minCoeff() < 0 || r.F.maxCoeff() >= r.V.rows()))
            throw std::invalid_argument("segment_remesh: a reference face refers to a vertex it does not have");
    }
    validate(rar);  // both before phase 1, so that a bad phase-2 option costs no remesh
    validate(angles);
    const auto start = std::chrono::steady_clock::now();
    mesh.delete_isolated_vertices();  // the result has none; nor may they widen the bound's box
    if (mesh.has_garbage()) mesh.garbage_collection();
    const Points V0 = mesh.points();
    const Faces F0 = mesh.faces();
    // Phase 2's bound is kept against the reference (the user's input, of which the mesh may be a
    // segmentation that moved vertices off it); the features come from the mesh itself.
    const Points& Vref = reference_surface ? reference_surface->V : V0;
    const Faces& Fref = reference_surface ? reference_surface->F : F0;
    SegmentRemeshReport report;
    SmallAngleOptions phase2 = angles;
    const double diagonal = bounding_box_diagonal(V0);
    const double reference_diagonal = reference_surface ? bounding_box_diagonal(Vref) : diagonal;
    phase2.max_error = resolve_max_error(phase2.max_error, reference_diagonal);
    // Phase 1's faces may be much coarser than the surface (adaptive mode), or the surface coarser
    // than the bound: its own samples would miss the surface's bends between them, which are at
    // the surface's vertices and along its edges.
    phase2.reference_points = reference_samples(Vref, Fref, phase2.max_error);

    // Locked vertices never move, so the caller's ones are recognised by position after phase 1
    // (indices change when RAR collects garbage).
    std::set<Key> caller_locked;
    for (int v = 0; v < mesh.vertices_size(); ++v)
        if (mesh.is_locked(v)) caller_locked.insert(key_of(mesh.position(v)));
    // The input's corners, border turns and creases that a remesh at its scale would cut beyond
    // the bound are kept through both phases (a box's corners and edges, a sheet's outline):
    // the corners locked, the creases constrained.
    // Without creases asked for (feature_angle_deg 0), only the border's corners.
    const double crease_error = rar.feature_angle_deg > 0 ? phase2.max_error : INFINITY;
    ScaleFeatures features = scale_features(mesh, crease_error, phase2.min_angle_deg);
    // A corner and a corner or a vertex of a sharp edge closer than the bound along a needle's
    // short side (an imprecise polyhedron's jog) are one point at the bound's scale: kept apart,
    // as corners and crease ends, they would pin the needle and its neighbours below any angle.
    // The reference stays the input as it was.
    if (std::isfinite(phase2.max_error) && !features.corners.empty()) {
        std::vector<int> sharp;
        for (int e = 0; e < mesh.edges_size(); ++e)
            if (!mesh.is_deleted_edge(e) && is_sharp_edge(mesh, e, kMinCreaseDeg))
                for (int i : {0, 1}) sharp.push_back(mesh.to_vertex(2 * e + i));
        report.welded = weld_short_edges(mesh, phase2.max_error, features.corners, sharp);
        if (report.welded > 0) features = scale_features(mesh, crease_error, phase2.min_angle_deg);
    }
    std::set<Key> kept = caller_locked;
    for (int v : features.corners) {
        if (!mesh.is_locked(v)) ++report.kept_corners;
        mesh.set_locked(v, true);
        kept.insert(key_of(mesh.position(v)));
    }
    Faces crease_segments(features.creases.size(), 3);
    for (size_t i = 0; i < features.creases.size(); ++i) {
        const int e = features.creases[i];
        mesh.set_feature(e, true);
        const int a = mesh.to_vertex(2 * e), b = mesh.to_vertex(2 * e + 1);
        crease_segments.row(static_cast<Eigen::Index>(i)) << a, b, b;
    }
    report.kept_creases = static_cast<int>(features.creases.size());

    for (int e = 0; e < mesh.edges_size(); ++e) {
        if (!is_label_boundary(mesh, e)) continue;
        ++report.boundary_edges;
        mesh.set_feature(e, true);
        for (int i : {0, 1}) {
            const int v = mesh.to_vertex(SurfaceMesh::halfedge_of_edge(e, i));
            if (!mesh.is_locked(v)) {
                mesh.set_locked(v, true);
                ++report.boundary_vertices;
            }
        }
    }
    // Phase 1's default bound is the reference's too (its distance is measured to the mesh).
    RemeshOptions phase1 = rar;
    if (reference_surface) phase1.max_error = resolve_max_error(phase1.max_error, reference_diagonal);
    report.remesh = remesh_in_place(mesh, phase1);  // the mesh is no longer the input on a throw anyway

    unlock_all_but(mesh, kept);
    // Phase 2 may move every other boundary and crease: fixed ones would keep the needles next to
    // them (sharp edges found at needle triangles are not creases); the error bound keeps true ones.
    // Phase 1's edges on the kept creases stay constrained (its constrained edges lie on the lines
    // they follow: on a crease both ends and the midpoint are on it).
    const double on_line_sq = std::pow(1e-9 * diagonal, 2);
    const std::unique_ptr<AabbTree> creases =
        features.creases.empty() ? nullptr : std::make_unique<AabbTree>(V0, crease_segments);
    auto on_crease = [&](int e) {
        const Vec3 &a = mesh.position(mesh.to_vertex(2 * e)), &b = mesh.position(mesh.to_vertex(2 * e + 1));
        return creases && creases->within(a, on_line_sq) && creases->within(b, on_line_sq) &&
               creases->within(0.5 * (a + b), on_line_sq);
    };
    for (int e = 0; e < mesh.edges_size(); ++e)
        if (!mesh.is_deleted_edge(e)) mesh.set_feature(e, mesh.is_feature(e) && on_crease(e));
    const AabbTree reference(Vref, Fref);  // built after phase 1, which has a tree of its own
    // Where phase 1 missed the bound (a tip or bend its sizing did not reach, its vertex cap),
    // phase 2 alone would keep the distance: each sample may stay as far as it starts.
    if (mesh.has_garbage()) mesh.garbage_collection();
    // The reference's own points between its vertices that phase 1 missed are repaired and held
    // like its vertices.
    const Points missed = missed_face_points(mesh, Vref, Fref, phase2.max_error);
    if (missed.rows() > 0) {
        Points& points = phase2.reference_points;
        const Eigen::Index before = points.rows();
        points.conservativeResize(before + missed.rows(), 3);
        points.bottomRows(missed.rows()) = missed;
    }
    insert_missed_points(mesh, reference, phase2.reference_points, phase2.max_error);
    report.angles = remove_small_angles(mesh, reference, phase2);
    // Phase 2 holds samples of the reference; between them the surfaces may pass the bound.
    pull_towards_reference(mesh, reference, Vref, Fref, phase2.reference_points, phase2.max_error, phase2.progress);
    // The result carries no constraints of its own (the caller's locks stay).
    unlock_all_but(mesh, caller_locked);
    for (int e = 0; e < mesh.edges_size(); ++e)
        if (!mesh.is_deleted_edge(e)) mesh.set_feature(e, false);
    report.degenerate = remove_degenerate_faces(mesh);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace lwr
