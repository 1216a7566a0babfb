// The defaults and limits of the pipeline's options, in one place: the option structs, the
// bindings and the checks (validate()) all read them from here.
#pragma once

#include "measures/triangle_quality.h"

namespace lwr {

//! Default bound on the distance to the input, as a fraction of its bounding-box diagonal.
constexpr double kDefaultMaxErrorFraction = 0.002;

//! \p max_error as given, or for 0 (every stage's "default") kDefaultMaxErrorFraction of
//! \p diagonal: the one place the default bound is resolved. Infinity (no bound) stays.
inline double resolve_max_error(double max_error, double diagonal) {
    return max_error == 0 ? kDefaultMaxErrorFraction * diagonal : max_error;
}

//! Crease angle of the pipeline when the caller sets none: edges whose faces' normals differ by
//! more are kept by phase 1, so a CAD crease is not cut by chords (fandisk: 0.54% -> 0.24%
//! Hausdorff at the input's vertex count), and segmentation does not translate their vertices.
//! Lower angles catch false creases at needle triangles (mannequin-devil).
constexpr double kDefaultCreaseAngleDeg = 80;

//! Phase 2's smallest angle: the measures' notion of a small angle.
constexpr double kDefaultMinAngleDeg = kSmallAngleDeg;
//! Default largest angle: the paper's own result (its Table 2, "Ours") stays below it; with
//! min_angle_deg >= 33.75 it holds by itself.
constexpr double kDefaultMaxAngleDeg = 112.5;

constexpr int kDefaultIterations = 10;  //!< RAR's iterations
constexpr int kMaxIterations = 1000;
constexpr int kMaxTargetVertices = 20000000;  //!< more is no remesh a user waits for
constexpr int kDefaultQualitySweeps = 10;     //!< phase 2's summed-quality sweeps
constexpr int kMaxQualitySweeps = 100;
constexpr int kDefaultMaxPasses = 100;  //!< phase 2's sweeps over the bad triangles

}  // namespace lwr
