// Error-driven sizing for the remesher: a target edge length per vertex of the reference (input)
// surface, capped where the remesh strays from the reference by more than a bound and graded so
// that neighbouring lengths differ by a bounded slope (what keeps the triangles well shaped).
#pragma once

#include "mesh/creases.h"
#include "mesh/surface_mesh.h"
#include "mesh/types.h"
#include "spatial/aabb_tree.h"

#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace lwr {

//! An edge of a reference mesh, a < b, with its length and its cut: bend_cut() of its length, at
//! most the mesh's mean edge length, and of its two faces' normals (0 on a border or a
//! non-manifold edge), scale_features()' measure of a bend. An edge whose cut is beyond
//! kFeatureCutBounds bounds is a coarse bend: only a coarse reference has them.
struct ReferenceEdge {
    int a, b;
    double length, cut;
};
//! The unique edges of (V, F), in increasing order of (a, b).
std::vector<ReferenceEdge> reference_edges(const Points& V, const Faces& F);

//! How far a remesh is from its reference, measured on samples (see SizingField::cap_by_error).
struct ErrorSample {
    double max_distance = 0;  //!< the largest sample distance, both directions
    int over_target = 0;      //!< samples farther than the target
};

//! A sizing field on a fixed reference mesh: size(i) = graded(base(i) * factor(i)), where the
//! factors in (0, 1] only shrink, by cap_by_error(). Interpolate it inside a reference face with
//! the barycentric coordinates of a closest point.
class SizingField {
public:
    //! \p V, \p F: the reference (the remesher's input; the field keeps them, pass them by
    //! std::move when the caller has no other use for them); \p base: a length per vertex
    //! of V (uniform remeshing: a constant). \p min_factor: the least factor cap_by_error() may
    //! reach; \p min_size: no size goes below it (the adaptive mode's min_edge_length; 0: none);
    //! \p gradation: the largest size change per unit of distance along reference edges.
    //! \throw std::invalid_argument when base has the wrong size or a non-positive entry.
    SizingField(Points V, Faces F, std::vector<double> base, double min_factor, double min_size, double gradation);

    //! Shrinks the factors where a chord of the size at curvature \p kappa (per reference vertex,
    //! negative: unknown) would cut the surface by more than \p coarse_cut (kappa size^2 / 8): down
    //! to the length whose chord cuts it by \p target, at least min_factor; only on a coarse reference
    //! (one with coarse bends at \p coarse_cut, see cap_by_error()): a dense one's remesh at its own
    //! scale follows its curvature, and a one-ring estimate there is noise. Before a first remesh
    //! at a size beyond the reference's features (a hole narrower than the length) collapses them
    //! into faces across, which no later refinement takes back.
    void cap_by_curvature(const std::vector<double>& kappa, double target, double coarse_cut);
    //! Shrinks the factors at the vertices of constraint lines (borders, kept creases) where a chord
    //! of the size would cut the line's turn \p kappa (per reference vertex, its turn over its
    //! segments' mean length; negative: none) by more than \p target: down to the length whose
    //! chord cuts it by \p target, at least min_factor. On any reference: a chord along a border
    //! stays in the surface, where the samples of cap_by_error() do not see it.
    void cap_lines_by_turn(const std::vector<double>& kappa, double target);
    //! Multiplies every base length by \p s > 0 (keeps the factors).
    void scale_base(double s);
    //! About how many vertices a mesh of equilateral triangles following the field has, from the
    //! mean size of each reference face (what the vertex count is steered by).
    double expected_vertices() const;
    //! The same count from the field as the remesher reads it, linear in each reference face: the
    //! integral of the density 2 / (sqrt(3) size^2). At least expected_vertices() (the density is
    //! convex in the size), and far more on a coarse reference whose faces span from short lengths
    //! at a bend to long ones: with integrated_edge_vertices(), what bounds the splits.
    double integrated_vertices() const;
    //! The vertices that splitting each reference edge down to the field adds, the integral of
    //! 1 / size along it: a remesh starting from a coarse reference subdivides its edges before
    //! any collapse, and around a fan of many long edges, or along a long thin face, these exceed
    //! the face integral.
    double integrated_edge_vertices() const;
    //! Whether some reference edge is a coarse bend at \p coarse_cut (see cap_by_error()): only a
    //! coarse reference has one.
    bool has_coarse_bends(double coarse_cut) const;
    //! Scales the base lengths so that expected_vertices() is about \p count (nothing happens
    //! when either is not positive, e.g. for a reference without area).
    void scale_to_vertices(double count);

    //! Measures the distance from the reference to \p mesh on samples (reference vertices and
    //! edge midpoints, and along the coarse bends: edges whose bend a chord over their length,
    //! at most the reference's mean edge length, would cut by more than \p coarse_cut (bend_cut();
    //! the scale of scale_features()), which only a coarse reference has). On a dense reference the reverse direction
    //! follows: where the remesh is close to every reference point its chords are close too, as long as it stays on the
    //! reference, which the remesher's projection ensures. On a coarse one a remesh edge may span a concave bend whose
    //! samples lie near other edges, so the midpoints of the remesh's edges nearest a reference face at a coarse bend
    //! are measured too, and shrink that face's vertices. Where a sample is farther than \p target, the factors of
    //! its reference vertices shrink by sqrt(target / distance) (chord error grows with the square of the length; at
    //! such a coarse bend by target / distance: a cut bend shrinks linearly), at most by half per call (a quarter at a
    //! coarse bend), then the sizes are graded again. Factors stay at least min_factor but at those coarse bends, whose
    //! lengths may go down to a few targets. \p fixed_count: the caller keeps the vertex count (scale_to_vertices());
    //! then at most the worst 10% of the samples refine per call, so that where the count cannot meet the target the
    //! error evens out instead of every length shrinking and the steering scaling them all back up.
    ErrorSample cap_by_error(const SurfaceMesh& mesh, double target, bool fixed_count, double coarse_cut = INFINITY);

    //! The distance from reference vertex \p i to the mesh at the last cap_by_error() (-1 before).
    double distance(int i) const { return distance_.empty() ? -1.0 : distance_[i]; }
    //! The reference's vertices (the V given to the constructor).
    const Points& vertices() const { return V_; }
    //! The base length per reference vertex.
    const std::vector<double>& base() const { return base_; }
    //! The graded size per reference vertex.
    const std::vector<double>& sizes() const { return size_; }
    //! The reference's faces (the F given to the constructor).
    const Faces& faces() const { return F_; }

private:
    void grade();
    //! Where a chord of the size would cut the curvature \p kappa (per reference vertex) by more
    //! than \p cut, the factor falls to the length whose chord cuts it by \p target.
    void cap_where_cut(const std::vector<double>& kappa, double cut, double target);
    //! Whether reference edge e is a coarse bend (see cap_by_error()).
    bool coarse_bend(int e, double coarse_cut) const { return cut_[e] > coarse_cut; }
    //! How many sample points group i has: vertex i (i < n), else edge i - n.
    int sample_count(int i, double coarse_cut) const;
    //! Sample point j of the k of group i.
    Vec3 sample_point(int i, int j, int k) const;

    Points V_;
    Faces F_;
    std::vector<double> base_, factor_, size_, area_;  // area_ per reference face
    double min_factor_, min_size_, gradation_;
    std::vector<int> adjacency_start_, adjacency_;  // reference vertex neighbours (CSR)
    std::vector<double> adjacency_length_;          // per adjacency_ entry: the edge's length
    std::vector<std::array<int, 2>> edges_;         // unique reference edges
    std::vector<double> cut_;                       // per edge: ReferenceEdge::cut
    std::vector<double> length_;                    // per edge: ReferenceEdge::length
    std::vector<double> distance_;                  // last distance per sample group (vertices, then edges)
    int calls_ = 0;
    std::unique_ptr<AabbTree> reference_;  // of (V_, F_), built at the first cap_by_error()
};

}  // namespace lwr
