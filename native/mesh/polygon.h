// Triangulating one polygon of an input file (a face with more than three corners).
#pragma once

#include "mesh/types.h"

#include <array>
#include <vector>

namespace lwr {

//! Triangles covering the polygon whose corners are \p corners, in order, as index triples into
//! \p corners, turning the same way as the polygon. A convex polygon gets the fan from its first
//! corner; any other is ear-clipped in the plane of its Newell normal, so a non-convex polygon
//! never folds over itself. A polygon with no area (all corners on a line) gets the fan.
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec3>& corners);

}  // namespace lwr
