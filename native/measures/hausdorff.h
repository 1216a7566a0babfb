// Sampled Hausdorff distance between two triangle meshes.
#pragma once

#include "mesh/progress.h"
#include "mesh/types.h"

namespace lwr {

//! Two-sided sampled Hausdorff distance: the larger of max over samples of mesh 1 of the distance
//! to mesh 2 and the reverse. Each mesh is sampled at its (referenced) vertices, its edge midpoints
//! and deterministic low-discrepancy points inside the faces, distributed by area, about 10 per
//! face in all. With \p spacing > 0 (a fraction of the larger bounding-box diagonal) a face has
//! at least one sample per cell of that size and an edge points a quarter of it apart (each at
//! most 2e6 more per mesh, the spacing grown beyond): a peak between the default samples, on a
//! coarse mesh's big face or along an edge, is read within about that spacing.
//! The result is symmetric in the two meshes. The queries run on max_threads() threads, in
//! slices between which the calling thread reports \p progress (the share of samples done).
//! \throw std::invalid_argument when a mesh has no faces, an index is out of range, a used vertex
//! is not finite, or the spacing is negative or not a number.
//! \throw Cancelled when \p progress returned false
double hausdorff_distance(const Points& V1, const Faces& F1, const Points& V2, const Faces& F2,
                          const Progress& progress = {}, double spacing = 0);

//! hausdorff_distance() as a percentage of the bounding-box diagonal of the FIRST mesh (V1).
//! \throw std::invalid_argument as hausdorff_distance(), and when that diagonal is zero.
double hausdorff_percent(const Points& V1, const Faces& F1, const Points& V2, const Faces& F2,
                         const Progress& progress = {}, double spacing = 0);

}  // namespace lwr
