#include "mesh/validate.h"

#include <stdexcept>
#include <string>

namespace lwr {

SurfaceMesh validated_mesh(const Points& V, const Faces& F, const char* who) {
    const std::string prefix = std::string(who) + ": ";
    if (F.rows() == 0) throw std::invalid_argument(prefix + "the mesh has no faces");
    for (Eigen::Index v = 0; v < V.rows(); ++v)
        if (!V.row(v).allFinite())
            throw std::invalid_argument(prefix + "vertex " + std::to_string(v) + " has a non-finite coordinate");
    try {
        return SurfaceMesh::from_arrays(V, F);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(prefix + e.what());
    }
}

}  // namespace lwr
