// Bounding-volume hierarchy over the triangles of a mesh, for closest-point and ray queries.
#pragma once

#include "mesh/types.h"

#include <limits>
#include <vector>

namespace lwr {

//! The closest point of triangle (a, b, c) to \p p (Ericson, Real-Time Collision Detection 5.1.5);
//! \p bary receives its barycentric coordinates with respect to a, b, c (they sum to 1).
//! Degenerate triangles are handled as the segments they collapse to.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& bary);

//! Result of a closest-point query.
struct ClosestPoint {
    Vec3 point = Vec3::Zero();  //!< the closest point on the mesh
    int face = -1;              //!< its triangle, a row index of the F the tree was built from
    double sq_distance = 0;     //!< squared distance from the query point
    Vec3 bary = Vec3::Zero();   //!< barycentric coordinates of point in triangle `face`
};

//! Where the ray origin + t * direction, t >= 0, meets triangle (a, b, c), from either side
//! (Moeller and Trumbore 1997): true with \p t and the hit's barycentric coordinates \p bary,
//! false when it misses, lies in the triangle's plane or the triangle has no area.
bool ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b, const Vec3& c, double& t,
                  Vec3& bary);

//! Result of a ray query.
struct RayHit {
    int face = -1;  //!< the first triangle hit, a row index of the F the tree was built from; -1: none
    double t = std::numeric_limits<double>::infinity();  //!< the hit is origin + t * direction
    Vec3 bary = Vec3::Zero();                            //!< its barycentric coordinates in `face`
};

//! Median-split AABB hierarchy over triangles. The tree copies the triangle corners, so it stays
//! valid after V and F are gone. Queries are const and touch no shared mutable state, so several
//! threads may query one tree at the same time. Each thread remembers the triangle its last query
//! of a tree found and tries it first (callers query along the mesh, so the next answer is
//! usually that triangle or beside it); answers never depend on it.
class AabbTree {
public:
    //! How a node's triangles are split between its children, by their centroids along the longest
    //! axis of the centroids' box. Median: halves; the tree every answer is defined by (ties go to
    //! the first triangle of its visiting order). Middle: at the middle of that axis (a median split
    //! where that leaves a side less than a quarter), one pass instead of a selection: the same
    //! nearest distances, but a tie between equally near triangles (to a rounding) may go to another
    //! one, so only for callers that read the distance alone.
    enum class Split { Median, Middle };

    //! Builds the tree over the triangles F of V.
    //! \throw std::invalid_argument when F is empty, an index is out of range or a used vertex is
    //! not finite.
    AabbTree(const Points& V, const Faces& F, Split split = Split::Median);

    //! The point of the mesh nearest to \p q, which must be finite (ties go to the first triangle found).
    ClosestPoint closest_point(const Vec3& q) const;

    //! Same result as closest_point(q), ties included; \p hint_sq_distance is a guessed upper bound
    //! on the squared distance (e.g. from a nearby earlier query) used to prune from the start. When
    //! no triangle lies within it the search runs again unbounded, so a bad hint costs time, never
    //! correctness.
    ClosestPoint closest_point(const Vec3& q, double hint_sq_distance) const;

    //! Same result as closest_point(q) (up to ties between equally near triangles); the distance
    //! to triangle \p hint_face (e.g. the answer for a nearby earlier query) prunes from the start.
    //! A hint outside [0, face_count()) is ignored.
    ClosestPoint closest_point_near(const Vec3& q, int hint_face) const;

    //! Whether some triangle lies within squared distance \p sq_distance of \p q: a bound check
    //! that stops at the first such triangle and never searches beyond the bound.
    bool within(const Vec3& q, double sq_distance) const { return within_face(q, sq_distance) >= 0; }
    //! within()'s test, returning a triangle within the bound (a row of F), or -1 for none.
    int within_face(const Vec3& q, double sq_distance) const;

    //! The first triangle met by the ray origin + t * direction, 0 <= t <= \p t_max, from either
    //! side (ties go to the first triangle found); face -1 when the ray meets none. t is in units of
    //! \p direction, which need not be of unit length.
    //! \throw std::invalid_argument when origin or direction is not finite or direction is zero.
    RayHit ray_cast(const Vec3& origin, const Vec3& direction,
                    double t_max = std::numeric_limits<double>::infinity()) const;

    //! Number of triangles in the tree.
    int face_count() const { return static_cast<int>(face_.size()); }

private:
    // A node's two children, their boxes in float, rounded outwards (they still contain their
    // triangles), axis by axis with the two children side by side: one cache line, and one
    // load and conversion per axis bound gives both children's values.
    struct alignas(64) Children {
        float lo[3][2], hi[3][2];
        int first[2];  // leaf: first triangle slot; inner node: index of its pair in children_
        int count[2];  // leaf: number of triangles; 0 for an inner node
    };
    // A triangle's own box, float and rounded outwards like the nodes': the leaves' cheap test.
    struct TriangleBox {
        float lo[3], hi[3];
    };

    // Depth first over the nodes whose key (a lower bound of what the box's triangles can give;
    // +inf: nothing; root_key for the root, box_key(pair, key0, key1) for a node's pair of
    // children) is at most `bound`, the smaller key first, calling
    // leaf(slot) for each triangle of those leaves until it returns true; `bound` may
    // shrink meanwhile. The closest-point and ray queries differ only in their keys and leaves.
    template <class BoxKey, class Leaf>
    void traverse(const double& bound, double root_key, BoxKey&& box_key, Leaf&& leaf) const;
    // traverse() keyed by the squared distance to q, triangles whose own boxes lie beyond `bound`
    // skipped.
    template <class Leaf>
    void visit(const Vec3& q, const double& bound, Leaf&& leaf) const;
    // Searches for anything nearer than `best` (face == -1: nothing yet, then within its
    // sq_distance) and returns the better of the two.
    ClosestPoint search(const Vec3& q, ClosestPoint best) const;
    // The closest point of the triangle in `slot`.
    ClosestPoint on_slot(const Vec3& q, int slot) const;

    // The slot of this thread's last answer from this tree, when it is valid (else -1).
    int last_slot() const;
    void remember(int slot) const;

    unsigned id_;  // tells the trees apart for the per-thread last answer
    float root_lo_[3], root_hi_[3];
    int root_first_, root_count_;  // as Children::first and count
    std::vector<Children> children_;
    std::vector<Vec3> corners_;     // 3 per triangle, in leaf order
    std::vector<TriangleBox> box_;  // per triangle slot
    std::vector<int> face_;         // original face index per triangle slot
    std::vector<int> slot_;         // triangle slot per original face index
};

}  // namespace lwr
