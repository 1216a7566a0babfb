// Consistent face orientation: the documented repair for meshes whose faces disagree about
// which side is outside (common in imported models), which SurfaceMesh::from_arrays refuses.
#pragma once

#include "mesh/types.h"

namespace lwr {

struct OrientReport {
    int flipped = 0;  //!< faces whose vertex order was reversed
    int parts = 0;    //!< edge-connected parts of the mesh
};

//! Reverses faces of F so that every edge shared by two faces is used in opposite directions.
//! Each edge-connected part keeps the orientation most of its faces already have, so a mesh that
//! is consistent already is returned unchanged. Only the vertex order inside faces changes.
//! \throw std::invalid_argument naming the edge when an edge has more than two faces, and naming
//!        a face when a part cannot be oriented (a Moebius strip); also for an index out of
//!        range or a face repeating a vertex.
OrientReport orient_faces(Faces& F, int n_vertices);

}  // namespace lwr
