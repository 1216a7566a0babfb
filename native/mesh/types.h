// Basic types shared by every part of the core: the array form meshes enter and leave in.
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

namespace lwr {

using Vec3 = Eigen::Vector3d;

//! n x 3 vertex positions, row-major so that numpy arrays map onto it directly.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
//! m x 3 vertex indices of triangles, counter-clockwise seen from outside.
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
//! One integer per face (segment labels).
using Labels = Eigen::VectorXi;

//! A mesh in array form, as it is read, written and handed across the Python boundary.
struct MeshArrays {
    Points V;
    Faces F;
};

}  // namespace lwr
