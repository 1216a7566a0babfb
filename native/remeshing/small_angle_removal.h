// Phase 2 of the paper's remeshing (Khan et al. 2018, Sec. 3.3): removing every angle below a
// threshold with local operations, after Hu et al. 2017 ("minimal angle improvement"). Bad
// triangles are processed smallest angle first; for each, edge collapse, edge flip, vertex
// relocation and Rivara longest-edge splitting are tried in that order, each simulated on its local
// patch and accepted only when the patch's minimum angle rises (splits, the last resort, only need
// valid, unfolded children) and the surface stays within max_error of the reference. Triangles
// wider than max_angle are bad too and go through the same operations, after the narrow ones.
// A quality pass follows: flips and relocations that raise the triangle quality while keeping
// every angle in range and the error bound.
#pragma once

#include "measures/hausdorff.h"
#include "mesh/progress.h"
#include "mesh/surface_mesh.h"
#include "remeshing/defaults.h"
#include "spatial/aabb_tree.h"

namespace lwr {

struct SmallAngleOptions {
    double min_angle_deg = kDefaultMinAngleDeg;  //!< triangles with a smaller angle are bad
    //! Triangles with a larger angle are bad too, repaired after the small ones by the same
    //! operations (a corner 1 degree too wide weighs like one 1 degree too narrow); 180 -> off.
    double max_angle_deg = kDefaultMaxAngleDeg;
    double max_error = 0;  //!< bound on the distance to the reference; 0 -> 0.002 * the mesh's bbox diagonal
    int max_passes = kDefaultMaxPasses;  //!< full sweeps over the remaining bad triangles
    //! Points on the reference that must stay within max_error of the result too (or no farther
    //! than they start), besides the start mesh's own vertices and face centroids (projected):
    //! e.g. the reference's vertices, where the reference is finer than the mesh.
    Points reference_points;
    //! After the repairs: sweeps of flips and relocations that raise the summed triangle quality
    //! Q, then a worst-first pass over the poorest faces (raising the smallest Q, not lowering
    //! the sum), each move kept only when its new faces have every angle in [min_angle_deg,
    //! max_angle_deg] and the error bound holds (so it adds no bad triangle); 0 -> none. The
    //! sweeps stop at the first one without a move.
    int quality_sweeps = kDefaultQualitySweeps;  //!< in [0, kMaxQualitySweeps]
    Progress progress;                           //!< the repairs (by faces repaired), then the quality sweeps
};

struct SmallAngleReport {
    int bad_before = 0, bad_after = 0;  //!< triangles with an angle below min_angle_deg
    //! Of bad_after, those whose smallest angle lies between two constrained edges (borders,
    //! features) at a vertex that cannot move: an input corner sharper than min_angle_deg, which
    //! the repair leaves as it is.
    int pinned_after = 0;
    int wide_before = 0, wide_after = 0;               //!< triangles with an angle above max_angle_deg
    double min_angle_before = 0, min_angle_after = 0;  //!< degrees
    int collapses = 0, flips = 0, splits = 0, relocations = 0, passes = 0;
    //! The repairs stopped at their budget of attempts (faces tried and vertex relocations tried,
    //! half a one per face of the start mesh plus a constant):
    //! bad_after may then be high for a mesh that is mostly needles.
    bool attempts_exhausted = false;
    int quality_moves = 0;       //!< flips and relocations of the quality pass
    double quality_seconds = 0;  //!< of seconds, those of the quality pass
    double seconds = 0;
};

//! Removes angles below options.min_angle_deg from \p mesh, keeping every vertex, edge midpoint and
//! face centroid that an operation creates or moves within max_error of \p reference, and the
//! samples of the reference (the start mesh's vertices and centroids projected onto it, and
//! options.reference_points) within max_error of the mesh, or no farther than they started.
//! Locked vertices never move and are never removed. Border vertices and vertices on exactly two
//! constrained (is_feature) edges only slide along those edges; other vertices on constrained edges
//! stay. Border and constrained edges are never flipped, nor edges between faces of different
//! labels; labels follow the faces. The mesh is garbage-collected at the end and stays valid.
//! What could not be repaired is in the report (bad_after), never hidden.
//! \throw std::invalid_argument for invalid options (see validate())
//! \throw Cancelled when options.progress asks to stop (the mesh is then valid but partly processed)
SmallAngleReport remove_small_angles(SurfaceMesh& mesh, const AabbTree& reference,
                                     const SmallAngleOptions& options = {});

//! The one check of the options remove_small_angles() takes: min_angle_deg in (0, 60),
//! max_angle_deg in (60, 180], max_error >= 0 (0: the default, infinity: unbounded),
//! max_passes >= 1, quality_sweeps in [0, kMaxQualitySweeps].
//! \throw std::invalid_argument naming the first bad option and its value
void validate(const SmallAngleOptions& options);

}  // namespace lwr
