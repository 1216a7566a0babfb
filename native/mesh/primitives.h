// Meshes with known geometry, for tests, fuzzing and benchmarks.
#pragma once

#include "mesh/types.h"

namespace lwr {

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
//! Loop-free midpoint subdivision: every triangle into four (positions not smoothed).
MeshArrays subdivide_midpoint(const MeshArrays& mesh);

}  // namespace lwr
