// Values on the face corners of one triangle mesh carried onto the corners of another that lies
// on (or near) the same surface, by projection, as Blender's Data Transfer ("nearest face
// interpolated") does: what keeps UV maps and colours through a remesh.
#pragma once

#include "mesh/types.h"

#include <Eigen/Core>

namespace lwr {

//! Row-major values, one row per face corner: row 3 f + j is corner j of triangle f.
using CornerValues = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

//! Corner values of (V, F) from those of the source (Vs, Fs): corner j of triangle f takes the
//! values of the source triangle closest to a point just inside that corner of f (not the corner
//! itself, so that a corner on a UV seam takes the values of the side its own triangle lies on),
//! interpolated barycentrically at the corner's closest point on that triangle. A corner at a
//! source corner of that triangle takes its values exactly.
//! \throw std::invalid_argument when Fs or F is empty, an index is out of range, a coordinate or
//! value is not finite, or \p source_values has not 3 Fs.rows() rows.
CornerValues transfer_corner_values(const Points& Vs, const Faces& Fs, const CornerValues& source_values,
                                    const Points& V, const Faces& F);

}  // namespace lwr
