// The one check of a mesh given as arrays, shared by every entry point that needs a valid
// manifold triangle mesh (live-wire, segmentation, remeshing, the Python bindings).
#pragma once

#include "mesh/surface_mesh.h"
#include "mesh/types.h"

namespace lwr {

//! Builds the mesh after checking, in this order: at least one face, finite positions, then
//! everything SurfaceMesh::from_arrays checks (index range, repeated vertex in a face,
//! inconsistent orientation, non-manifold edges and vertices). Loose parts are allowed.
//! \throw std::invalid_argument "<who>: <what>" naming the vertex or face at fault
SurfaceMesh validated_mesh(const Points& V, const Faces& F, const char* who);

}  // namespace lwr
