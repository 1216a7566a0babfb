#include "mesh/validate.h"

#include <stdexcept>
#include <string>

namespace lwr {

std::string position_problem(const Vec3& p, long v) {
    return "vertex " + std::to_string(v) +
           (p.allFinite() ? " has a coordinate beyond +-1e15 (use smaller units)" : " has a non-finite coordinate");
}

SurfaceMesh validated_mesh(const Points& V, const Faces& F, const char* who) {
    const std::string prefix = std::string(who) + ": ";
    if (F.rows() == 0) throw std::invalid_argument(prefix + "the mesh has no faces");
    for (Eigen::Index v = 0; v < V.rows(); ++v)
        if (!is_valid_position(V.row(v).transpose()))
            throw std::invalid_argument(prefix + position_problem(V.row(v).transpose(), v));
    try {
        return SurfaceMesh::from_arrays(V, F);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(prefix + e.what());
    }
}

}  // namespace lwr
