#include "segmentation/segmentation.h"
#include "mesh/validate.h"

#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "remeshing/defaults.h"
#include "segmentation/embedding.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace lwr {

namespace {

using segmentation_detail::Embedding;
using segmentation_detail::Polyline;

std::string where(int c, int i) { return "curve " + std::to_string(c) + ", point " + std::to_string(i); }

//! Checks the curve against the mesh and returns it as a polyline with positions recomputed from
//! the indices (so that a stale `position` cannot disagree with the mesh).
Polyline validated_polyline(const SurfaceMesh& mesh, const Curve& curve, int c) {
    const int n = static_cast<int>(curve.points.size());
    if (curve.closed && n < 3)
        throw std::invalid_argument("segment: closed curve " + std::to_string(c) + " has " + std::to_string(n) +
                                    " points, needs at least 3");
    if (!curve.closed && n < 2)
        throw std::invalid_argument("segment: open curve " + std::to_string(c) + " has " + std::to_string(n) +
                                    " points, needs at least 2");
    const int nv = mesh.vertices_size();
    Polyline line;
    line.closed = curve.closed;
    for (int i = 0; i < n; ++i) {
        const CurvePoint& p = curve.points[i];
        if (p.on_vertex()) {
            if (p.vertex >= nv)
                throw std::invalid_argument("segment: " + where(c, i) + ": vertex " + std::to_string(p.vertex) +
                                            " does not exist");
            line.p.push_back(mesh.position(p.vertex));
            continue;
        }
        if (p.edge_v0 < 0 || p.edge_v1 < 0 || p.edge_v0 >= nv || p.edge_v1 >= nv ||
            mesh.find_halfedge(p.edge_v0, p.edge_v1) < 0)
            throw std::invalid_argument("segment: " + where(c, i) + ": edge (" + std::to_string(p.edge_v0) + ", " +
                                        std::to_string(p.edge_v1) + ") does not exist");
        if (!(p.t > 0 && p.t < 1))
            throw std::invalid_argument("segment: " + where(c, i) + ": t = " + std::to_string(p.t) +
                                        " is outside (0, 1)");
        line.p.push_back((1 - p.t) * mesh.position(p.edge_v0) + p.t * mesh.position(p.edge_v1));
    }
    for (int i = 0; i < line.segments(); ++i) {
        const int j = (i + 1) % n;
        if (segmentation_detail::common_face(mesh, curve.points[i], curve.points[j]) < 0)
            throw std::invalid_argument("segment: " + where(c, i) + " and point " + std::to_string(j) +
                                        " lie on no common face");
    }
    return line;
}

//! Labels 0..k-1 by flood fill over edges that are not constrained; returns k.
int label_by_flood_fill(SurfaceMesh& m) {
    for (int f = 0; f < m.faces_size(); ++f) m.set_label(f, -1);
    int k = 0;
    std::vector<int> stack;
    for (int f0 = 0; f0 < m.faces_size(); ++f0) {
        if (m.is_deleted_face(f0) || m.label(f0) >= 0) continue;
        m.set_label(f0, k);
        stack.assign(1, f0);
        while (!stack.empty()) {
            const int f = stack.back();
            stack.pop_back();
            const int h0 = m.halfedge_of_face(f);
            int h = h0;
            do {
                const int g = SurfaceMesh::opposite(h);
                const int nf = m.face(g);
                if (nf >= 0 && !m.is_feature(SurfaceMesh::edge(h)) && m.label(nf) < 0) {
                    m.set_label(nf, k);
                    stack.push_back(nf);
                }
                h = m.next(h);
            } while (h != h0);
        }
        ++k;
    }
    return k;
}

//! New triangles touching a curve with an angle below min_angle.
int count_small_angle_faces(const Embedding& emb) {
    const SurfaceMesh& m = emb.mesh;
    int count = 0;
    for (int f : emb.changed_faces) {
        if (m.is_deleted_face(f)) continue;
        const auto t = m.face_vertices(f);
        if (!emb.on_curve(t[0]) && !emb.on_curve(t[1]) && !emb.on_curve(t[2])) continue;
        if (triangle_min_angle(m.position(t[0]), m.position(t[1]), m.position(t[2])) < emb.min_angle) ++count;
    }
    return count;
}

}  // namespace

SegmentResult segment(const Points& V, const Faces& F, const std::vector<Curve>& curves,
                      const SegmentOptions& options) {
    if (!(options.snap_fraction >= 0 && options.snap_fraction < 0.5))
        throw std::invalid_argument("segment: snap_fraction must be in [0, 0.5)");
    if (!(options.min_angle_deg >= 0 && options.min_angle_deg < 60))
        throw std::invalid_argument("segment: min_angle_deg must be in [0, 60)");
    if (!(options.max_error >= 0))
        throw std::invalid_argument("segment: max_error must be 0 (the default), positive or infinite");
    report_progress(options.progress, 0);
    SegmentResult result;
    result.mesh = validated_mesh(V, F, "segment");
    report_progress(options.progress, 0.05);
    SurfaceMesh& mesh = result.mesh;
    std::vector<Polyline> lines;
    for (int c = 0; c < static_cast<int>(curves.size()); ++c) lines.push_back(validated_polyline(mesh, curves[c], c));

    const bool refine = options.method == SegmentOptions::Method::Refine;
    {  // the embedding's properties leave the mesh with it
        Embedding emb(mesh, static_cast<int>(curves.size()), options.min_angle_deg, refine, options.snap_fraction);
        const double max_error = resolve_max_error(options.max_error, bounding_box_diagonal(V));
        std::optional<AabbTree> surface;
        if (refine && std::isfinite(max_error) && !curves.empty()) {
            surface.emplace(V, F);
            emb.input_surface = &*surface;
            emb.surface_tolerance_sq = std::pow(kRefineErrorShare * max_error, 2);
        }
        // Building the mesh and the tree take about a tenth of the time; labelling the rest.
        report_progress(options.progress, 0.1);
        emb.progress = options.progress;
        emb.progress_from = 0.1;
        emb.progress_to = 0.9;
        if (refine)
            segmentation_detail::refine(emb, curves, lines, options);
        else
            segmentation_detail::cut(emb, curves, lines);

        result.segments = label_by_flood_fill(mesh);
        result.gaps = emb.gaps;
        result.moved_vertices = emb.moved_count;
        result.small_angle_faces = count_small_angle_faces(emb);
        report_progress(options.progress, 0.95);
        // Live elements keep their order through garbage_collection(): the sources line up.
        const int n_input_faces = static_cast<int>(F.rows()), n_input_vertices = static_cast<int>(V.rows());
        for (int f = 0; f < mesh.faces_size(); ++f)
            if (!mesh.is_deleted_face(f))
                result.face_source.push_back(f < n_input_faces && !emb.face_changed[f] ? f : -1);
        for (int v = 0; v < mesh.vertices_size(); ++v)
            if (!mesh.is_deleted_vertex(v)) result.vertex_source.push_back(v < n_input_vertices ? v : -1);
    }
    mesh.garbage_collection();
    result.added_vertices = mesh.n_vertices() - static_cast<int>(V.rows());
    result.unlabeled_left = 0;
    for (int f = 0; f < mesh.faces_size(); ++f) result.unlabeled_left += mesh.label(f) < 0;
    report_progress(options.progress, 1);
    return result;
}

}  // namespace lwr
