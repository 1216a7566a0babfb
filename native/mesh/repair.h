// Repairs for inputs that SurfaceMesh::from_arrays refuses but that have one obvious meaning.
#pragma once

#include "mesh/types.h"

namespace lwr {

//! Gives every fan of faces around a vertex its own vertex: where two parts touch at a vertex
//! (a bow tie, two cones tip to tip), the faces around it form more than one fan (faces joined
//! through edges they share with exactly one other face), and from_arrays refuses it as a
//! non-manifold vertex. The first fan keeps the vertex, each further one gets a copy at the same
//! position appended to V, so existing vertex indices stay valid. Returns the number of copies.
//! Edges with more than two faces are left as they are, with their vertices.
//! \throw std::invalid_argument for a face index out of range
int split_nonmanifold_vertices(Points& V, Faces& F);

}  // namespace lwr
