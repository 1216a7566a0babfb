// Sampled Hausdorff distance between two triangle meshes.
#pragma once

#include "mesh/progress.h"
#include "mesh/types.h"

namespace lwr {

//! Two-sided sampled Hausdorff distance: the larger of max over samples of mesh 1 of the distance
//! to mesh 2 and the reverse. Each mesh is sampled at its (referenced) vertices, its edge midpoints
//! and deterministic low-discrepancy points inside the faces, distributed by area. With
//! \p samples_per_unit_area_hint == 0 the face samples bring the total to about 10 per face;
//! with a positive hint each face gets about hint * area samples (at most 1e7 per mesh).
//! The result is symmetric in the two meshes. The queries run on max_threads() threads, in
//! slices between which the calling thread reports \p progress (the share of samples done).
//! \throw std::invalid_argument when a mesh has no faces, an index is out of range, a used vertex
//! is not finite, or the hint is negative.
//! \throw Cancelled when \p progress returned false
double hausdorff_distance(const Points& V1, const Faces& F1, const Points& V2, const Faces& F2,
                          int samples_per_unit_area_hint = 0, const Progress& progress = {});

//! hausdorff_distance() as a percentage of the bounding-box diagonal of the FIRST mesh (V1).
//! \throw std::invalid_argument as hausdorff_distance(), and when that diagonal is zero.
double hausdorff_percent(const Points& V1, const Faces& F1, const Points& V2, const Faces& F2,
                         int samples_per_unit_area_hint = 0, const Progress& progress = {});

}  // namespace lwr
