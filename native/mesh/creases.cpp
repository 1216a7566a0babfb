#include "mesh/creases.h"

#include "measures/triangle_quality.h"

#include <cmath>

namespace lwr {

namespace {

bool reliable_normal(const SurfaceMesh& m, int f) {
    const auto c = m.face_vertices(f);
    return triangle_min_angle(m.position(c[0]), m.position(c[1]), m.position(c[2])) >= kReliableNormalAngleDeg;
}

}  // namespace

bool is_sharp_edge(const SurfaceMesh& m, int e, double angle_deg) {
    const int f0 = m.face(2 * e), f1 = m.face(2 * e + 1);
    if (f0 < 0 || f1 < 0) return false;
    return m.face_normal(f0).dot(m.face_normal(f1)) < std::cos(angle_deg * M_PI / 180.0) &&
           reliable_normal(m, f0) && reliable_normal(m, f1);
}

}  // namespace lwr
