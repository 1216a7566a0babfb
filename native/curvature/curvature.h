// Per-vertex principal curvatures and directions: the input of the live-wire metric and of the
// adaptive-remeshing sizing field.
#pragma once

#include "mesh/surface_mesh.h"

#include <Eigen/Core>

#include <vector>

namespace lwr {

//! Principal curvatures per vertex index of the mesh (deleted and isolated vertices: zeros).
struct Curvature {
    Eigen::VectorXd k1, k2;    //!< k1 >= k2, signed: positive where the surface is convex
    std::vector<Vec3> d1, d2;  //!< unit tangent directions of k1 and k2 (orthogonal)
};

//! Cohen-Steiner–Morvan normal-cycle tensor over each vertex's one-ring (signed dihedral angle
//! x edge length x edge-direction outer product, summed over the edges of the one-ring, link
//! edges at half weight, divided by the one-ring's area), then `smoothing_iterations` rounds of
//! area-weighted averaging of the tensor over the closed one-ring (diffusion; the tensors live
//! in world coordinates, so averaging needs no frame transport).
//! Border edges carry no dihedral angle, so border vertices under-estimate curvature.
//! \throw std::invalid_argument if smoothing_iterations is outside [0, 1000].
Curvature principal_curvatures(const SurfaceMesh& mesh, int smoothing_iterations = 2);

}  // namespace lwr
