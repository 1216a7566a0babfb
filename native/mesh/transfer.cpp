#include "mesh/transfer.h"

#include "mesh/parallel.h"
#include "spatial/aabb_tree.h"

#include <stdexcept>
#include <string>

namespace lwr {

namespace {
// How far towards its triangle's centroid a corner is moved before projecting: far enough to
// fall on the right side of a seam edge, near enough to keep the corner's own values.
constexpr double kInset = 1e-3;
}  // namespace

CornerValues transfer_corner_values(const Points& Vs, const Faces& Fs, const CornerValues& source_values,
                                    const Points& V, const Faces& F) {
    if (Fs.rows() == 0) throw std::invalid_argument("transfer_corner_values: the source has no faces");
    if (F.rows() == 0) throw std::invalid_argument("transfer_corner_values: the target has no faces");
    if (source_values.rows() != 3 * Fs.rows())
        throw std::invalid_argument("transfer_corner_values: " + std::to_string(source_values.rows()) +
                                    " rows of values for " + std::to_string(3 * Fs.rows()) +
                                    " source corners (3 per triangle)");
    if (!source_values.allFinite()) throw std::invalid_argument("transfer_corner_values: a source value is not finite");
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int j = 0; j < 3; ++j)
            if (F(f, j) < 0 || F(f, j) >= V.rows())
                throw std::invalid_argument("transfer_corner_values: target face " + std::to_string(f) +
                                            " has a vertex index out of range");
    if (!V.allFinite()) throw std::invalid_argument("transfer_corner_values: a target vertex is not finite");
    const AabbTree tree(Vs, Fs);  // checks the source's indices and coordinates
    CornerValues out(3 * F.rows(), source_values.cols());
    parallel_for(static_cast<int>(F.rows()), [&](int f) {
        const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
        const Vec3 centroid = (a + b + c) / 3.0;
        int hint = -1;
        for (int j = 0; j < 3; ++j) {
            const Vec3 corner = V.row(F(f, j));
            const Vec3 q = corner + kInset * (centroid - corner);
            const ClosestPoint cp = hint < 0 ? tree.closest_point(q) : tree.closest_point_near(q, hint);
            hint = cp.face;
            // The weights are those of the corner itself in the triangle found, so a corner at a
            // source corner takes that corner's values exactly (untouched faces keep their UVs).
            const Eigen::Index s = 3 * static_cast<Eigen::Index>(cp.face);
            Vec3 bary;
            closest_point_on_triangle(corner, Vs.row(Fs(cp.face, 0)), Vs.row(Fs(cp.face, 1)), Vs.row(Fs(cp.face, 2)),
                                      bary);
            out.row(3 * static_cast<Eigen::Index>(f) + j) = bary[0] * source_values.row(s) +
                                                            bary[1] * source_values.row(s + 1) +
                                                            bary[2] * source_values.row(s + 2);
        }
    });
    return out;
}

}  // namespace lwr
