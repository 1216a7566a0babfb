// Repairs for inputs that SurfaceMesh::from_arrays refuses but that have one obvious meaning.
#pragma once

#include "mesh/surface_mesh.h"
#include "mesh/types.h"

#include <vector>

namespace lwr {

//! Gives every fan of faces around a vertex its own vertex: where two parts touch at a vertex
//! (a bow tie, two cones tip to tip), the faces around it form more than one fan (faces joined
//! through edges they share with exactly one other face), and from_arrays refuses it as a
//! non-manifold vertex. The first fan keeps the vertex, each further one gets a copy at the same
//! position appended to V, so existing vertex indices stay valid. Returns the number of copies.
//! Edges with more than two faces are left as they are, with their vertices.
//! \throw std::invalid_argument for a face index out of range
int split_nonmanifold_vertices(Points& V, Faces& F);

//! The faces of (V, F) that are degenerate (is_degenerate_triangle), in increasing order.
//! \pre every index of F is in range
std::vector<int> degenerate_faces(const Points& V, const Faces& F);

struct DegenerateReport {
    int removed = 0;  //!< degenerate faces removed
    int left = 0;     //!< degenerate faces no operation could remove
};

//! Removes the degenerate faces of \p m, each by the operation that leaves the surface as it is:
//! where two corners (nearly) coincide, the short edge collapses (never removing a locked
//! vertex); where a corner lies on the opposite edge, that edge flips (not a border, feature or
//! label-boundary edge), which splits the neighbour at that corner. Where these undo each other
//! (a crumpled fold), the last rounds collapse an edge of the face whatever normal it turns, as
//! long as no face becomes degenerate. Garbage is collected.
DegenerateReport remove_degenerate_faces(SurfaceMesh& m);

//! Collapses the edges of \p m shorter than \p distance that join one of \p corners to another or
//! to a vertex of \p sharp and are the short side of a needle, shortest first, each into the end
//! that stays (never removing a locked vertex, a border vertex or one on a label boundary, and
//! folding nothing): the jogs of an imprecise polyhedron's lines below the error bound, whose
//! corners would otherwise pin needles no repair can lift. Garbage is collected. Returns the
//! number of collapses.
int weld_short_edges(SurfaceMesh& m, double distance, const std::vector<int>& corners, const std::vector<int>& sharp);

}  // namespace lwr
