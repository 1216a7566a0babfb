// Error control of the remesher (Remesher, remesher.h): after an iteration the distance from the
// input to the remesh is measured and the sizing field shrinks where it exceeds the target; tall
// cone points the remesh keeps cutting get a vertex pinned on them.
#include "mesh/creases.h"
#include "mesh/parallel.h"
#include "remeshing/remesher.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace lwr {

namespace {

// Error control: the sizing field shrinks where samples are farther from the input than this
// fraction of max_error (the sampled Hausdorff distance also sees points between the samples).
constexpr double kErrorTarget = 0.4;
// A cut cone point is pinned when a measurement finds it over the error target and no nearer than
// this fraction of the measurement before: shorter edges did not bring the remesh closer to it.
constexpr double kConeStall = 0.8;
// Cones lower than this many times max_error over their neighbours are left to the error
// control: on scans they are spikes of noise or small tips, and pinning them pulls the remesh
// off the surface around them and costs vertices.
constexpr double kConeHeight = 5;
// Uniform mode with target_vertices: where one of the last kCountGrowthMeasurements error
// measurements exceeds kCountYield * max_error (the count misses the bound by far, not by the
// margin graded lengths can take back), the vertex goal grows by the ratio to max_error, at most
// by kMaxCountStep per measurement.
constexpr int kCountGrowthMeasurements = 2;
constexpr double kCountYield = 1.5, kMaxCountStep = 2;

}  // namespace

// On a coarse input, a first remesh at a length beyond the input's features (a CAD part's hole
// narrower than it, a rounded edge) collapses them into faces across, which the error control's
// later refinement does not take back: those faces' corners lie on the input and its samples lie
// near other faces (CGAL's anchor: discs across a hole, 4 % of the diagonal off). So where a chord
// of the length cuts the curvature by more than a coarse bend does, the field starts at the length
// that cuts it by the error target (SizingField::cap_by_curvature()). Vertices of a constraint line
// take the line's turn over its segments' mean length: the surface's estimate is meaningless
// across a crease.
// A constraint line's turn is capped on any input (SizingField::cap_lines_by_turn()): a border edge
// that cuts a bend of its outline (a plate's bolt hole, a rounded corner) stays in the surface's
// plane, where the error control's samples of the input lie on it, so no measurement shortens it
// (CGAL's boeing: unstitched plates whose holes the remesh covered, 1.3 % of the diagonal off).
// A crease's chord does leave the surface, where the error control sees it, but only after the
// first passes, which left slivers along it (CGAL's turbine and man: 0 degrees without the cap).
// Not when the lengths are steered towards a vertex count: there the count grows with the measured
// error (update_sizing()), and with the lines capped it grew half as much, so the surface between
// them kept longer edges (the shared elephant at its input's count: 5526 vertices instead of 9826,
// the same distance, Q_avg 0.895 instead of 0.903).
void Remesher::cap_by_curvature(std::vector<double> kappa) {
    if (!std::isfinite(max_error_)) return;
    std::vector<double> turns(kappa.size(), -1.0);
    for (int v = 0; v < m_.vertices_size(); ++v) {
        if (m_.is_deleted_vertex(v) || vertex_freedom(m_, v) != Freedom::Slide) continue;
        Vec3 ends[2];
        int count = 0;
        m_.for_each_outgoing(v, [&](int h) {
            if (m_.is_feature(SurfaceMesh::edge(h)) && count < 2) ends[count++] = m_.position(m_.to_vertex(h));
        });
        if (count != 2) continue;
        const Vec3 a = ends[0] - m_.position(v), b = ends[1] - m_.position(v);
        const double la = a.norm(), lb = b.norm();
        if (!(la > 0) || !(lb > 0)) continue;
        const double turn = std::acos(std::clamp(-a.dot(b) / (la * lb), -1.0, 1.0));
        turns[v] = 2 * turn / (la + lb);
        kappa[v] = std::max(kappa[v], turns[v]);
    }
    sizing_->cap_by_curvature(kappa, kErrorTarget * max_error_, kFeatureCutBounds * max_error_);
    if (!steers_count()) sizing_->cap_lines_by_turn(turns, kErrorTarget * max_error_);
}

// Tall cone points, pinned where the remesh cuts them. Turns of sharp lines are not: on scans
// they are zigzags of noise, and a pinned vertex there pulls the remesh off the surface.
void Remesher::find_cones(double max_error) {
    for (int v : cone_vertices(m_, kConeHeight * max_error))
        if (vertex_freedom(m_, v) != Freedom::Fixed) cones_.push_back(v);
}

// A cone point the remesh cuts by more than the target is no chord error that shorter edges
// reduce (no vertex lands on the tip): the nearest free vertex moves onto the tip and stays there
// (a corner: unlocked after the run), unless that would turn one of its faces over.
void Remesher::pin_cut_cones(double target, RemeshReport& report) {
    std::vector<int> left;
    std::vector<double> last;
    for (size_t i = 0; i < cones_.size(); ++i) {
        const int c = cones_[i];
        const double d = sizing_->distance(c), before = cone_distance_.empty() ? -1 : cone_distance_[i];
        if (!(d > target) || !(before > 0) || d < kConeStall * before) {
            left.push_back(c);
            last.push_back(d);
            continue;
        }
        const Vec3 tip = sizing_->vertices().row(c).transpose();
        int best = -1;
        double best_sq = std::numeric_limits<double>::infinity();
        for (int v = 0; v < m_.vertices_size(); ++v) {
            if (m_.is_deleted_vertex(v) || m_.is_isolated(v) || vertex_freedom(m_, v) != Freedom::Free) continue;
            const double sq = (m_.position(v) - tip).squaredNorm();
            if (sq < best_sq) best_sq = sq, best = v;
        }
        bool folds = best < 0;
        if (!folds)
            m_.for_each_outgoing(best, [&](int h) {
                if (m_.is_border_halfedge(h)) return;
                const Vec3& a = m_.position(m_.to_vertex(h));
                const Vec3& b = m_.position(m_.to_vertex(m_.next(h)));
                if ((a - m_.position(best)).cross(b - m_.position(best)).dot((a - tip).cross(b - tip)) <= 0)
                    folds = true;
            });
        if (folds) {
            left.push_back(c);
            last.push_back(d);
            continue;
        }
        m_.set_position(best, tip);
        m_.set_locked(best, true);
        size_[best] = sizing_->sizes()[c];
        fixed_inputs_[best] = {c, true};
        ++report.corners;
    }
    cones_ = std::move(left);
    cone_distance_ = std::move(last);
}

void Remesher::update_sizing(int it, bool correct_count, RemeshReport& report) {
    // The mesh's vertices per vertex the field predicts, before the field changes.
    const double expected = sizing_->expected_vertices();
    bool resized = false;
    // The error is measured up to one iteration before the count is last steered, so that the
    // last steering sees a mesh that has followed the field.
    if (std::isfinite(report.max_error) && it + 3 < opt_.iterations) {
        // Coarse bends: those scale_features() would keep as creases, had they continued a line.
        const ErrorSample e = sizing_->cap_by_error(m_, kErrorTarget * report.max_error, correct_count,
                                                    kFeatureCutBounds * report.max_error);
        pin_cut_cones(kErrorTarget * report.max_error, report);
        report.measured_error = e.max_distance;
        report.samples_over_target = e.over_target;
        resized = e.over_target > 0;
        // The bound wins over the count: where the count cannot come within the bound (a coarse
        // input, whose every vertex is a corner the remesh cuts), it grows. Judged by the last
        // measurements only: the first ones see a mesh that has not followed the field yet.
        const bool late = it + 3 + kCountGrowthMeasurements >= opt_.iterations;
        if (correct_count && late && e.max_distance > kCountYield * report.max_error)
            vertex_goal_ *= std::min(kMaxCountStep, e.max_distance / report.max_error);
    }
    if (correct_count && expected > 0) {  // steer the lengths towards the vertex goal
        sizing_->scale_to_vertices(vertex_goal_ * expected / m_.n_vertices());
        resized = true;
    }
    if (!resized) return;
    for (int v = 0; v < m_.vertices_size(); ++v)
        if (fixed_inputs_[v].input >= 0) size_[v] = sizing_->sizes()[fixed_inputs_[v].input];
    // The others were just projected: projecting again finds their place quickly.
    parallel_for(m_.vertices_size(), [&](int v) {
        if (m_.is_deleted_vertex(v)) return;
        const Freedom freedom = vertex_freedom(m_, v);
        if (freedom != Freedom::Fixed) project(v, freedom, 1e-12 * size_[v] * size_[v]);
    });
}
}  // namespace lwr
