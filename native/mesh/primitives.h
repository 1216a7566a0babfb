// Meshes with known geometry, for tests, fuzzing and benchmarks.
#pragma once

#include "mesh/types.h"

namespace lwr {

//! Every generator here throws std::invalid_argument (naming itself) for non-finite or
//! non-positive sizes and before making more than this many faces.
constexpr double kMaxPrimitiveFaces = 50'000'000;

//! Unit sphere: an icosahedron subdivided `level` times (20 * 4^level faces).
MeshArrays icosphere(int level);
//! Torus around the z axis, radii R > r, n x m quads split into triangles.
MeshArrays torus(double R, double r, int n, int m);
//! Open cylinder of radius r and height h along z (two border loops).
MeshArrays cylinder(double r, double h, int n_around, int n_up);
//! Flat square grid [0,1]^2 with nx x ny cells (one border loop).
MeshArrays grid(int nx, int ny);
//! Axis-aligned box [-1,1]^3 with n x n cells per side (closed, sharp creases).
MeshArrays box(int n);
//! Loop-free midpoint subdivision: every triangle into four (positions not smoothed), `times` times.
//! \throw std::invalid_argument for times outside 0..16, an index out of range or too many faces
MeshArrays subdivide_midpoint(const MeshArrays& mesh, int times = 1);

}  // namespace lwr
