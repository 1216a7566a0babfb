// Phase 2's local operations (internal, not part of the public API): the state the small-angle
// repair and the quality optimisation share (the mesh, the angle bounds, the error bound) and the
// moves both make, each simulated on its patch and checked against the error bound before it is
// applied: edge flips and vertex relocations.
#pragma once

#include "measures/triangle_quality.h"
#include "mesh/progress.h"
#include "mesh/surface_mesh.h"
#include "remeshing/error_bound.h"
#include "remeshing/freedom.h"
#include "spatial/aabb_tree.h"

#include <algorithm>
#include <array>
#include <limits>
#include <vector>

namespace lwr {

// The least rise of a local minimum angle score (degrees) that counts as an improvement, so that
// no endless chain of negligible gains can run.
constexpr double kMinGain = 1e-3;
// Likewise for the quality Q of the faces a move of the quality optimisation replaces: their
// summed Q, or in the worst-first pass their smallest. A larger step (1e-2) stops too early: the
// mean Q of an adaptive remesh can then end below plain RAR's.
constexpr double kMinQualityGain = 1e-3;

//! What a relocation maximises over the vertex's ring: the smallest angle score (the repair), or
//! the smallest quality Q with every angle in [theta, max_angle] (the worst-first pass).
enum class Objective { Angle, Quality };

//! Quality Q of candidate triangles: summed, and the smallest.
double summed_quality(const std::vector<Tri>& tris);
double min_quality(const std::vector<Tri>& tris);

class LocalEditor {
public:
    //! \pre mesh has no garbage
    LocalEditor(SurfaceMesh& mesh, const AabbTree& reference, double theta, double max_angle, double max_error,
                const Points& reference_points, Progress progress);

    SurfaceMesh& mesh() { return m_; }
    const SurfaceMesh& mesh() const { return m_; }
    ErrorBound& bound() { return bound_; }
    double theta() const { return theta_; }

    //! Counts one step of a loop and reports progress (the fraction last set) now and then.
    void tick();
    void set_fraction(double fraction) { fraction_ = fraction; }
    double fraction() const { return fraction_; }
    const Progress& progress() const { return progress_; }

    // ---- angle scores ---------------------------------------------------------------------------
    //! What every repair decision ranks by: the smallest angle, lowered below theta by as much as
    //! the largest angle exceeds max_angle (so a wide triangle is bad, after the narrow ones).
    double angle_score(const Vec3& a, const Vec3& b, const Vec3& c) const {
        const AngleRange r = triangle_angle_range(a, b, c);
        return r.max > max_angle_ ? std::min(r.min, theta_ - (r.max - max_angle_)) : r.min;
    }
    double face_score(int f) const {
        const auto t = m_.face_vertices(f);
        return angle_score(m_.position(t[0]), m_.position(t[1]), m_.position(t[2]));
    }
    //! Smallest face_score() over faces; +inf for none.
    double min_face_score(FaceList faces) const;
    //! Smallest angle_score() of candidate triangles, or kInvalidScore when one turns over or
    //! degenerates. Stops at the first triangle below \p floor (most candidates fail: the rest need
    //! not be scored).
    double candidate_score(const std::vector<Tri>& tris, double floor = -std::numeric_limits<double>::infinity()) const;
    //! !(candidate_score(tris, floor) < floor), the same answer, with most triangles judged by
    //! their corners' dot products (no atan2) where they lie clearly on one side of the floor.
    bool candidates_reach(const std::vector<Tri>& tris, double floor) const;
    //! Below every valid score: a wide triangle's score is negative (down to theta - (180 -
    //! max_angle)), so a finite sentinel could rank a folded candidate above a wide face.
    static constexpr double kInvalidScore = -std::numeric_limits<double>::infinity();

    // ---- quality Q --------------------------------------------------------------------------------
    double face_quality(int f) const;
    double summed_face_quality(FaceList faces) const;
    double min_face_quality(FaceList faces) const;
    //! summed_quality() of candidate triangles, or -1 when one has an angle outside
    //! [theta, max_angle], turns over or degenerates.
    double summed_quality_in_range(const std::vector<Tri>& tris) const;
    //! min_quality() of candidate triangles, or -1 as for summed_quality_in_range() and when their
    //! summed quality is below \p sum_floor (lifting the worst faces must not cost the mean).
    double min_quality_in_range(const std::vector<Tri>& tris, double sum_floor) const;

    // ---- constraints ------------------------------------------------------------------------------
    bool constrained(int e) const { return m_.is_border_edge(e) || m_.is_feature(e); }
    Freedom freedom(int v) const;
    std::vector<int> faces_of(int v) const;

    // ---- rings --------------------------------------------------------------------------------------
    struct RingFace {
        int f, a, b;  // face (v, a, b), counter-clockwise
        Vec3 normal;  // f's, which its replacements must not turn away from
    };
    //! The faces around a vertex; closed unless the vertex is on the border.
    struct Ring {
        std::vector<RingFace> faces;
        bool closed = false;
    };
    void ring_of(int v, Ring& ring) const;
    //! The ring's faces with v at p, in \p tris.
    void ring_tris(const Ring& ring, const Vec3& p, std::vector<Tri>& tris) const;

    // ---- flips --------------------------------------------------------------------------------------
    //! Not constrained (border or feature), a valid flip for the mesh, and between faces of one label.
    bool flippable(int e) const;
    //! The two faces of a flippable e and the two triangles flipping it would make.
    struct FlipCandidate {
        std::array<int, 2> faces;
        std::vector<Tri> tris;
    };
    FlipCandidate flip_candidate(int e) const;
    //! summed_quality() of flip_candidate()'s triangles, without the rest of the candidate.
    double flipped_quality(int e) const;
    //! Flips e when the candidate keeps the error bound (the faces keep their indices).
    bool flip_within_error(int e, const FlipCandidate& c);

    // ---- relocations ----------------------------------------------------------------------------------
    //! The mean of v's neighbours moved into v's tangent plane; the mean neighbour distance in
    //! \p length.
    Vec3 tangent_centre(int v, double* length = nullptr) const;
    //! \p centre (near v) projected onto the reference.
    Vec3 projected_centre(int v, const Vec3& centre) const;
    //! tangent_centre() projected onto the reference.
    Vec3 laplacian_centre(int v, double* length = nullptr) const {
        return projected_centre(v, tangent_centre(v, length));
    }
    //! Moves v to the candidate position maximising the objective over its ring, if that rises
    //! and the error bound holds.
    bool relocate(int v, Objective objective);
    //! Moves v to p and its faces' samples with it. \pre the move was checked
    void move(int v, const Vec3& p, const std::vector<int>& faces);

private:
    //! Whether triangle (a, b, c), not degenerate, has an angle_score() below \p floor.
    bool below_score(const Vec3& a, const Vec3& b, const Vec3& c, double floor) const;
    //! Candidate positions for v: the paper's Laplacian-centre search for a free vertex, positions
    //! along its two constrained edges for a sliding one.
    void relocation_candidates(int v, Freedom fr, std::vector<Vec3>& out) const;

    SurfaceMesh& m_;
    ErrorBound bound_;
    const double theta_, max_angle_;
    Progress progress_;
    double fraction_ = 0;  // the progress last reported
    long ticks_ = 0;
};

}  // namespace lwr
