// A traced curve on the mesh: the output of live-wire and the input of segmentation.
#pragma once

#include "mesh/types.h"

#include <vector>

namespace lwr {

//! Where a curve point lies on the mesh it was traced on (the input arrays' indices).
struct CurvePoint {
    Vec3 position = Vec3::Zero();
    //! At a mesh vertex: its index, and edge_v0 == edge_v1 == -1.
    int vertex = -1;
    //! Inside the edge (edge_v0, edge_v1), at position = (1 - t) p[edge_v0] + t p[edge_v1],
    //! 0 < t < 1. Consecutive points of a curve always lie on the boundary of one common face.
    int edge_v0 = -1, edge_v1 = -1;
    double t = 0.0;

    bool on_vertex() const { return vertex >= 0; }
};

struct Curve {
    std::vector<CurvePoint> points;  //!< in order; for a closed curve the last is not repeated
    bool closed = false;
    //! Index into `points` of each control vertex the curve was traced through, in order.
    std::vector<int> control_points;
};

}  // namespace lwr
