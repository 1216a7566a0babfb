// The remesher behind remesh() (internal, not part of the public API): one class whose methods
// are RAR's steps, defined by step in remeshing.cpp (setup, split, collapse, flip, projection,
// the iteration loop), tangential_smoothing.cpp and error_control.cpp (the sizing field capped
// by the measured distance to the input, and cone pinning).
#pragma once

#include "mesh/progress.h"
#include "mesh/surface_mesh.h"
#include "remeshing/freedom.h"
#include "remeshing/remeshing.h"
#include "remeshing/sizing.h"
#include "spatial/aabb_tree.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace lwr {

// Dunyach et al.: split above 4/3 of the target length, collapse below 4/5 of it.
constexpr double kSplitRatio = 4.0 / 3.0;
constexpr double kCollapseRatio = 4.0 / 5.0;
// Uniform mode: a collapse or flip may move the surface by at most this fraction of the local
// target length (adaptive mode uses the tolerance). Keeps thin tips and ridges (the lion's ears).
// With error control 0.1: a looser limit makes the control fight the collapses (cut fins are
// refined and cut again, and the count grows without end). Without it the limit alone guards the
// surface, and 0.2 lets the short edges beside thin fins go (a tighter one leaves small angles).
constexpr double kShapeDeviation = 0.1, kUncontrolledShapeDeviation = 0.2;
// Loops over the mesh's elements report progress (and honour a cancel) this often.
constexpr int kProgressEvery = 4096;

//! How a vertex with \p constrained constrained edges may move (locked and isolated: Fixed).
Freedom freedom_of(const SurfaceMesh& m, int v, int constrained);
Freedom vertex_freedom(const SurfaceMesh& m, int v);

class Remesher {
public:
    Remesher(SurfaceMesh& mesh, const RemeshOptions& options) : m_(mesh), opt_(options) {}
    Remesher(const Remesher&) = delete;
    ~Remesher() {
        m_.remove_property(fixed_inputs_);
        m_.remove_property(size_);
        m_.remove_property(surface_face_);
        m_.remove_property(line_face_);
        m_.remove_property(part_);
    }

    RemeshReport run();

private:
    bool too_long(int v0, int v1) const {
        return (m_.position(v0) - m_.position(v1)).norm() > kSplitRatio * std::min(size_[v0], size_[v1]);
    }
    bool too_short(int v0, int v1) const {
        return (m_.position(v0) - m_.position(v1)).norm() < kCollapseRatio * std::min(size_[v0], size_[v1]);
    }

    //! How far a collapse or flip may move the surface near vertices with sizes s0, s1.
    //! Never more than max_error: the error control cannot repair what the last iterations cut.
    double max_deviation(int v0, int v1) const {
        const double shape = std::isfinite(max_error_) ? kShapeDeviation : kUncontrolledShapeDeviation;
        const double local = adaptive_ ? tolerance_ : shape * std::min(size_[v0], size_[v1]);
        return std::min(local, max_error_);
    }
    //! \p V, \p F: the input's arrays (the field keeps them).
    void setup_sizing(Points V, Faces F, RemeshReport& report);
    double uniform_length() const;
    //! Uniform with a vertex count and no length: the lengths are steered towards the count.
    bool steers_count() const { return !adaptive_ && opt_.target_edge_length == 0 && opt_.target_vertices > 0; }
    //! Caps the sizing field by the measured error and steers it towards the vertex count.
    void update_sizing(int it, bool correct_count, RemeshReport& report);
    //! Moves v onto the input (its line or the surface) and takes the input's sizing there.
    //! hint_sq_distance: an upper bound guess of the squared distance, for the tree search.
    void project(int v, Freedom freedom, double hint_sq_distance);
    //! Fills the per-part members and part_ when the input (V, F) = m_ has several parts.
    void split_parts(const Points& V, const Faces& F);
    void split_long_edges();
    double collapse_min_angle(int h) const;
    void collapse_short_edges();
    void flip_edges();
    //! Drops the deleted elements (the properties follow) and the mesh's spare capacity.
    void collect_garbage();
    void flatten_rings(std::vector<Freedom>& freedom);
    void cache_faces();
    Vec3 smoothing_step(int v, Freedom freedom) const;
    template <class OnLine>
    Vec3 line_step(int v, OnLine on_line) const;
    void smooth_and_project();
    void progress(int iteration, int pass) {
        fraction_ = (iteration + pass / 4.0) / opt_.iterations;
        report_progress(opt_.progress, fraction_);
    }
    //! Called per element of the passes' loops: reports the current fraction now and then.
    void tick() {
        if (++ticks_ % kProgressEvery == 0) report_progress(opt_.progress, fraction_);
    }

    SurfaceMesh& m_;
    const RemeshOptions& opt_;
    bool adaptive_ = false;
    double tolerance_ = 0;
    double vertex_goal_ = 0;  // the count steered at (uniform with target_vertices)
    double max_error_ = 0;    // the report's, infinite without error control
    double fraction_ = 0;     // the progress last reported
    bool vertex_cap_reached_ = false;
    int input_vertices_ = 0;  // a fine input may still split its long edges
    long ticks_ = 0;
    std::unique_ptr<AabbTree> surface_, lines_;  // the input surface and its constraint lines
    Faces line_F_;                               // (i, j, j) per constrained input edge
    //! An input of several parts (connected components): per part, a tree of its faces alone and
    //! those faces' rows of the input, and per input face its part and its row in that part's
    //! tree. A vertex whose nearest input point lies on another part is projected onto its own
    //! part instead: the part that nearly touches it would pull it across the gap and fold the
    //! mesh there. Empty for an input of one part.
    std::vector<std::unique_ptr<AabbTree>> part_surface_;
    std::vector<std::vector<int>> part_faces_;
    std::vector<int> face_part_, part_row_;
    // The field on the input, capped by the error; it holds the input's arrays.
    std::unique_ptr<SizingField> sizing_;
    struct FixedInput {
        int input = -1;       // the vertex of the input, -1 for a vertex that is not fixed
        bool corner = false;  // locked by the run itself (a corner), unlocked after it
    };
    //! Cone points of the input (cone_vertices()) not fixed yet: pinned once the remesh cuts them.
    std::vector<int> cones_;
    std::vector<double> cone_distance_;  // per cone, its distance at the last measurement
    //! Uniform mode: caps the field where the length would cut the input's curvature \p kappa
    //! (per input vertex, negative: unknown; constraint lines use their own turn) far beyond the
    //! bound (error_control.cpp).
    void cap_by_curvature(std::vector<double> kappa);
    //! Collects cones_: the input's tall cone points (see remesh()) that are not fixed.
    void find_cones(double max_error);
    void pin_cut_cones(double target, RemeshReport& report);
    // Per vertex of m_: whether it never moves (nor gets projected), its sizing, and the input
    // face resp. constraint line its last projection hit (-1: none yet), its next search's start.
    VertexProperty<FixedInput> fixed_inputs_ = m_.add_property<VertexProperty<FixedInput>>("remesh:fixed");
    VertexProperty<double> size_ = m_.add_property<VertexProperty<double>>("remesh:size");
    VertexProperty<int> surface_face_ = m_.add_property<VertexProperty<int>>("remesh:surface_face", -1);
    VertexProperty<int> line_face_ = m_.add_property<VertexProperty<int>>("remesh:line_face", -1);
    VertexProperty<int> part_ = m_.add_property<VertexProperty<int>>("remesh:part", 0);  // its input part
    // Per face of m_ for the current smoothing step (cache_faces).
    struct alignas(64) FaceCache {  // one cache line
        Vec3 normal;                // unit normal, zero when degenerate
        Vec3 centroid;
        double area2;   // twice the area
        double weight;  // its weight in the centroid of its corners: area / (mean size)^2
    };
    std::vector<FaceCache> faces_;
    // The topology, fixed while smoothing, flattened by flatten_rings(): per face its corners
    // and their slots in ring_face_; per vertex v its faces in ring order at
    // ring_face_[ring_begin_[v] .. ring_begin_[v + 1]), and per slot v's angle in that face.
    struct FaceCorners {
        int v[3];  // v[0] == -1: a deleted face
        int slot[3];
        double size;  // mean sizing of the corners
    };
    std::vector<FaceCorners> corners_;
    std::vector<int> ring_begin_, ring_face_;
    std::vector<double> ring_angle_;
};

}  // namespace lwr
