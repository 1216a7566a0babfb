// Phase 2's error bound (internal, not part of the public API): samples of the reference that ride
// on the mesh's faces, and the test that a local operation keeps the surface within max_error of
// the reference both ways.
#pragma once

#include "mesh/progress.h"
#include "mesh/surface_mesh.h"
#include "spatial/aabb_tree.h"

#include <array>
#include <utility>
#include <vector>

namespace lwr {

//! A point of the reference that must stay within the bound of the mesh, or no farther than it starts.
struct Sample {
    Vec3 q;
    double start_sq;  //!< its squared distance to the start mesh
};

//! A triangle an operation would create, with the unit normal it must not turn away from.
struct Tri {
    Vec3 a, b, c;
    Vec3 normal_ref;
    //! One of a closed ring around a: edge (b, c) stays as it is and (c, a) is the next
    //! triangle's (a, b), so their midpoints need no check of their own.
    bool in_closed_ring = false;
};

//! A read-only view of face indices (a vector or an array), as the operations hold them.
class FaceList {
public:
    FaceList(const std::vector<int>& faces) : first_(faces.data()), last_(faces.data() + faces.size()) {}
    template <size_t N>
    FaceList(const std::array<int, N>& faces) : first_(faces.data()), last_(faces.data() + N) {}
    const int* begin() const { return first_; }
    const int* end() const { return last_; }

private:
    const int* first_;
    const int* last_;
};

//! Points of the reference (\p V, \p F) for ErrorBound's reference_points: its vertices, and
//! points kReferenceSpacingBounds * \p max_error apart along its edges bent so much that a
//! chord over their length (at most the mean edge length) would cut them beyond max_error
//! (bend_cut(); scale_features()' measure), and those edges' midpoints: a coarse reference's
//! bends, and a dense one's creases. Between its vertices the mesh has no samples of its own
//! that keep such a bend (a remesh of a few large faces, or one that rounds a crease), and a
//! move could cut it unseen.
//! Without a finite bound > 0: the vertices.
Points reference_samples(const Points& V, const Faces& F, double max_error);
//! reference_samples()' spacing, in error bounds, while the points number at most
//! kReferenceSampleBudget or the reference's vertex count, whichever is larger.
constexpr double kReferenceSpacingBounds = 2;
constexpr double kReferenceSampleBudget = 1 << 16;

//! The points inside the faces of the reference (\p V, \p F), about kReferenceSpacingBounds *
//! \p max_error apart or wider (at most kFaceSampleBudget of them), that lie farther than
//! max_error from \p mesh.
//! A remesh whose faces fold across a large face of the reference can pass within the bound of
//! that face's corners and edge midpoints and still miss its inside (mannequin-devil, uniform:
//! 0.224 % of the diagonal against a bound of 0.2 %); reference_samples() has no point there.
//! Without a finite bound > 0: none.
Points missed_face_points(const SurfaceMesh& mesh, const Points& V, const Faces& F, double max_error);
//! Only the missed points are kept, so the grid costs bound checks alone (an early-out tree
//! query each): about 0.5 us a point, at the default bound some 70k on a closed shape.
constexpr double kFaceSampleBudget = 1 << 18;

//! Where phase 1 left the mesh farther than \p max_error from the reference (\p reference_points
//! beyond it, or the mesh's edge midpoints and face centroids beyond it from \p reference): in
//! the first round, a miss of at most kRepairReachBounds + kRepairShiftBounds bounds shifts the
//! free vertices of the nearest face (or the edge) together towards the reference point it missed
//! (the projection, for the mesh's own points), to kRepairReachBounds bounds of it, unless a face
//! turns or the faces then lie farther from the reference than the bound and than they did
//! (no vertex added, the faces' shapes kept); otherwise a vertex is inserted
//! on the nearest edge and moved onto that point, unless that turns a face over or takes its
//! faces farther from the reference than the bound and than they were; up to
//! kBoundRepairRounds rounds. Constrained edges are not split. Returns the vertices inserted.
//! Phase 2's bound then holds the mesh there (each sample may go no farther than it starts).
//! \pre mesh has no garbage
int insert_missed_points(SurfaceMesh& mesh, const AabbTree& reference, const Points& reference_points,
                         double max_error);
constexpr int kBoundRepairRounds = 3;
//! insert_missed_points()' largest shift and where it lands, in bounds.
constexpr double kRepairShiftBounds = 0.8, kRepairReachBounds = 0.5;
//! After phase 2: where the mesh and the reference (\p V, \p F) lie farther apart than
//! kPullFromBounds bounds (at \p reference_points, at points along the reference's edges
//! kReferenceSpacingBounds bounds apart, or at the mesh's edge midpoints and face centroids), the
//! free vertices of the nearest face (or the edge) shift together towards the reference, to
//! kPullToBounds bounds of that point, else one of them alone; kept unless a face turns, the
//! mesh's worst Q, angle or aspect ratio gets worse, the faces' summed Q or smallest angles drop
//! by more than kPullQualityCost / kPullAngleCostDeg a face, the miss gets no nearer, or a point
//! of the faces or of the reference near them goes farther than kPullFromBounds bounds and than
//! it was. Phase 2 holds its samples within the bound, but between them (along an edge of the
//! reference two to four bounds long, which has no sample inside) the surfaces can pass it
//! (mannequin-devil, adaptive: 1.04 bounds there). Up to kPullRounds rounds; returns the shifts
//! kept. Constrained, border and locked vertices stay. Collects the mesh's garbage first.
//! \throw Cancelled when \p progress asks to stop (the mesh is then valid, partly pulled)
int pull_towards_reference(SurfaceMesh& mesh, const AabbTree& reference, const Points& V, const Faces& F,
                           const Points& reference_points, double max_error, const Progress& progress = {});
constexpr double kPullFromBounds = 0.85, kPullToBounds = 0.75;
//! pull_towards_reference()'s largest shift, in bounds (a miss farther out stays as it is).
constexpr double kPullShiftBounds = 0.4;
constexpr int kPullRounds = 3;
//! What a shift may cost its faces' Q and smallest angle (degrees), a face on average: a shift
//! off a quality pass's optimum costs a little at second order.
constexpr double kPullQualityCost = 1e-4, kPullAngleCostDeg = 0.01;
//! ErrorBound::set_drift() of the quality pass. Its bound is a fraction of max_error, and the
//! faces cut the reference's gentle bends between its vertices and along its edges by up to
//! max_error at their scale: each sample there, held to its start distance, would refuse every
//! move that takes it a hair farther (a coarse knot: 1945 of its 5070 refusals, Q_avg 0.0008
//! lower). The bound itself still holds.
constexpr double kQualityDrift = 0.05;

class ErrorBound {
public:
    //! Samples the reference: the start mesh's vertices and face centroids projected onto it, and
    //! \p reference_points. \p progress is called with 0 every few thousand samples (a cancel
    //! throws Cancelled). \pre mesh has no garbage
    ErrorBound(SurfaceMesh& mesh, const AabbTree& reference, double max_error, const Points& reference_points,
               const Progress& progress = {});
    ErrorBound(const ErrorBound&) = delete;
    ~ErrorBound() { m_.remove_property(samples_); }

    //! \p hint_sq: a guess of the squared distance, for the search (0: none).
    Vec3 project(const Vec3& q, double hint_sq = 0) const {
        return (hint_sq > 0 ? ref_.closest_point(q, hint_sq) : ref_.closest_point(q)).point;
    }
    //! Whether q lies within the current bound of the reference.
    bool near_reference(const Vec3& q) const { return ref_.within(q, limit_sq_); }

    //! The squared bound operations are held to: max_error's, or a fraction of it (set_fraction).
    double limit_sq() const { return limit_sq_; }
    void set_fraction(double fraction) { limit_sq_ = fraction * fraction * max_error_sq_; }
    //! Whether a move may go as far as the patch it replaces where that is beyond the bound (on
    //! by default; see within_error()).
    void set_patch_allowance(bool on) { patch_allowance_ = on; }
    //! Lets a sample that starts beyond the current bound but within max_error go up to
    //! \p fraction of its start distance farther, never beyond max_error (0, the default: no
    //! farther than it starts). See kQualityDrift.
    void set_drift(double fraction) { drift_sq_ = (1 + fraction) * (1 + fraction); }

    //! Forward: centroids and edge midpoints of the new triangles (unless !sample_new) and the
    //! moved points lie within the bound of the reference, or, where the replaced faces'
    //! centroids and midpoints are farther, no farther than the farthest of those. Backward: the reference samples
    //! riding on the replaced faces lie within the bound of the new triangles.
    bool within_error(const std::vector<Tri>& tris, const std::vector<Vec3>& moved, FaceList old_faces,
                      bool sample_new = true) const;

    //! The samples taken off the faces an operation is about to replace, and the faces around them.
    struct Taken {
        std::vector<Sample> samples;
        std::vector<int> around;
        std::vector<int> from;  //!< the face each sample rode on
    };
    //! \p moving_within: the operation only moves the faces (a relocation, a flip), so that the
    //! samples stay among them.
    Taken take_samples(FaceList old_faces, bool moving_within = false);
    //! Hands the samples to the nearest of the faces an operation created and those around them
    //! (after take_samples(..., moving_within): those around only for a sample the new faces
    //! do not cover, i.e. one a face around covers).
    void give_samples(Taken& taken, FaceList new_faces);

private:
    //! The largest squared distance from the faces' centroids and edge midpoints to the reference.
    double patch_distance_sq(FaceList faces) const;
    //! The faces sharing a vertex with old_faces but not among them; operations leave them as they are.
    std::vector<int> surrounding(FaceList old_faces) const;
    //! Whether a face of `faces` lies within sqrt(\p sq) of q.
    bool any_within(const Vec3& q, const std::vector<int>& faces, double sq) const;

    SurfaceMesh& m_;
    const AabbTree& ref_;
    const double max_error_sq_;
    double limit_sq_ = max_error_sq_;  // the squared bound of the current pass
    FaceProperty<std::vector<Sample>> samples_;
    bool patch_allowance_ = true;
    double drift_sq_ = 1;                   // (1 + set_drift()'s fraction)^2
    long generation_ = 0;                   // changes of the mesh (take_samples), for the cache below
    mutable std::vector<int> patch_faces_;  // the last patch_distance_sq() query and result
    mutable double patch_sq_ = 0;
    mutable long patch_generation_ = -1;
};

}  // namespace lwr
