// The paper's two-phase remeshing of a segmented mesh (Khan et al. 2018, Sec. 3.3): phase 1 runs
// RAR on every segment with the segment boundaries locked, phase 2 unlocks them and removes the
// small angles globally against the original surface.
#pragma once

#include "mesh/creases.h"
#include "mesh/repair.h"
#include "remeshing/remeshing.h"
#include "remeshing/small_angle_removal.h"

namespace lwr {

struct SegmentRemeshReport {
    RemeshReport remesh;          //!< phase 1
    SmallAngleReport angles;      //!< phase 2
    int boundary_vertices = 0;    //!< vertices on label boundaries locked during phase 1
    int boundary_edges = 0;       //!< label-boundary edges constrained during phase 1
    int kept_corners = 0;         //!< input corners locked through both phases (scale_features())
    int kept_creases = 0;         //!< input edges kept as creases through both phases (scale_features())
    int welded = 0;               //!< input edges shorter than the bound collapsed first (weld_short_edges())
    DegenerateReport degenerate;  //!< the degenerate faces phase 2 left, removed at the end
    double seconds = 0;
};

//! Remeshes \p mesh in place in the two phases of the paper. First the input's features at its
//! own scale (scale_features() with the phase-2 bound and min_angle_deg: a coarse polyhedron's
//! corners and edges, a sheet's outline; with rar.feature_angle_deg 0 the border's corners alone)
//! are locked (corners) and constrained (creases) for both phases. Phase 1: every
//! vertex on a label boundary is locked and every label-boundary edge constrained, then
//! remesh(mesh, rar). Phase 2: those locks are cleared (the caller's own locked vertices and the
//! kept corners stay locked) and only the edges on kept creases stay constrained (label
//! boundaries, creases of rar.feature_angle_deg and the caller's features may all move, within
//! the error bound; borders stay borders); then remove_small_angles() against
//! \p reference (the user's input when \p mesh is its segmentation; nullptr: the surface
//! \p mesh had on entry), sampled at its vertices and between them (reference_points).
//! angles.max_error == 0 means 0.002 * that surface's bbox diagonal. The features are always
//! those of \p mesh. Labels stay on the faces throughout. Last, the degenerate faces phase 2
//! could not repair are removed (remove_degenerate_faces), so that none leaves the pipeline.
//! The result has no locks but the caller's and no constrained edges.
//! \throw std::invalid_argument for a mesh without faces, a reference without faces or with an
//!        index out of range, and for invalid options (see remesh() and remove_small_angles())
//! \throw Cancelled when a progress callback asks to stop
SegmentRemeshReport segment_remesh(SurfaceMesh& mesh, const RemeshOptions& rar, const SmallAngleOptions& angles,
                                   const MeshArrays* reference = nullptr);

}  // namespace lwr
