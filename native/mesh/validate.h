// The one check of a mesh given as arrays, shared by every entry point that needs a valid
// manifold triangle mesh (live-wire, segmentation, remeshing, the Python bindings).
#pragma once

#include "mesh/surface_mesh.h"
#include "mesh/types.h"

#include <string>

namespace lwr {

//! Largest accepted coordinate magnitude: beyond it squared lengths and the live-wire's float
//! distances overflow (a mesh at 1e50 traced curves with no points). Blender scenes are far below.
constexpr double kMaxCoordinate = 1e15;

//! Finite and within +-kMaxCoordinate: the one test of an input position.
inline bool is_valid_position(const Vec3& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxCoordinate; }

//! "vertex <v> has a non-finite coordinate" or "... a coordinate beyond +-1e15", for messages.
std::string position_problem(const Vec3& p, long v);

//! Builds the mesh after checking, in this order: at least one face, valid positions, then
//! everything SurfaceMesh::from_arrays checks (index range, repeated vertex in a face,
//! inconsistent orientation, non-manifold edges and vertices). Loose parts are allowed.
//! \throw std::invalid_argument "<who>: <what>" naming the vertex or face at fault
SurfaceMesh validated_mesh(const Points& V, const Faces& F, const char* who);

}  // namespace lwr
