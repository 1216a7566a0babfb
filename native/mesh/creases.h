// Sharp edges: where the surface has a crease that remeshing keeps and segmentation must not cut.
#pragma once

#include "mesh/surface_mesh.h"

namespace lwr {

//! Crease angle of the pipeline when the caller sets none: edges whose faces' normals differ by
//! more are kept by phase 1, so a CAD crease is not cut by chords (fandisk: 0.54% -> 0.24%
//! Hausdorff at the input's vertex count), and segmentation does not translate their vertices.
//! Lower angles catch false creases at needle triangles (mannequin-devil).
constexpr double kDefaultCreaseAngleDeg = 80;

//! Faces with a smaller angle (degrees) are needles whose normals do not define sharp edges.
constexpr double kReliableNormalAngleDeg = 5.0;

//! Whether interior edge e is sharp: the normals of its two faces differ by more than angle_deg
//! and both faces are well enough shaped for their normals to mean something. False on borders.
bool is_sharp_edge(const SurfaceMesh& m, int e, double angle_deg);

}  // namespace lwr
