#include "measures/quality.h"

#include "measures/triangle_quality.h"
#include "mesh/surface_mesh.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace lwr {

void check_face_indices(int n_vertices, const Faces& F) {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int i = 0; i < 3; ++i)
            if (F(f, i) < 0 || F(f, i) >= n_vertices)
                throw std::invalid_argument("face " + std::to_string(f) + ": vertex index " + std::to_string(F(f, i)) +
                                            " out of range (" + std::to_string(n_vertices) + " vertices)");
}

Eigen::VectorXi vertex_valences(int n_vertices, const Faces& F) {
    // Each undirected edge once: sort (min, max) pairs and count distinct ones per end.
    std::vector<std::pair<int, int>> edges;
    edges.reserve(3 * F.rows());
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int i = 0; i < 3; ++i) {
            const int a = F(f, i), b = F(f, (i + 1) % 3);
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    Eigen::VectorXi valence = Eigen::VectorXi::Zero(n_vertices);
    for (const auto& [a, b] : edges) {
        ++valence[a];
        ++valence[b];
    }
    return valence;
}

double bounding_box_diagonal(const Points& V) {
    if (V.rows() == 0) return 0.0;
    return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

Eigen::VectorXd face_min_angles(const Points& V, const Faces& F) {
    check_face_indices(static_cast<int>(V.rows()), F);
    Eigen::VectorXd angles(F.rows());
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        angles[f] = triangle_min_angle(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
    return angles;
}

Eigen::VectorXd face_max_angles(const Points& V, const Faces& F) {
    check_face_indices(static_cast<int>(V.rows()), F);
    Eigen::VectorXd angles(F.rows());
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        angles[f] = triangle_shape(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))).max_angle;
    return angles;
}

QualityReport quality(const Points& V, const Faces& F) {
    const int nv = static_cast<int>(V.rows());
    check_face_indices(nv, F);
    QualityReport r;
    r.vertices = nv;
    r.faces = static_cast<int>(F.rows());
    if (F.rows() == 0) return r;

    r.q_min = std::numeric_limits<double>::infinity();
    r.angle_min = 180.0;
    double q_sum = 0, angle_sum = 0, ar_sum = 0;
    int small = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const TriangleShape s = triangle_shape(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
        r.q_min = std::min(r.q_min, s.q);
        q_sum += s.q;
        r.angle_min = std::min(r.angle_min, s.min_angle);
        r.angle_max = std::max(r.angle_max, s.max_angle);
        angle_sum += s.min_angle;
        r.ar_max = std::max(r.ar_max, s.ar);
        ar_sum += s.ar;
        if (s.min_angle < kSmallAngleDeg) ++small;
    }
    const double m = static_cast<double>(F.rows());
    r.q_avg = q_sum / m;
    r.angle_min_avg = angle_sum / m;
    r.ar_avg = ar_sum / m;
    r.small_angle_percent = 100.0 * small / m;

    const Eigen::VectorXi valence = vertex_valences(nv, F);
    int regular = 0;
    for (int v = 0; v < nv; ++v) regular += valence[v] >= 5 && valence[v] <= 7;
    r.regular_percent = nv > 0 ? 100.0 * regular / nv : 0.0;
    return r;
}

double mean_edge_length(const SurfaceMesh& m) {
    double sum = 0;
    int count = 0;
    for (int e = 0; e < m.edges_size(); ++e)
        if (!m.is_deleted_edge(e)) sum += m.edge_length(e), ++count;
    return count > 0 ? sum / count : 0.0;
}

}  // namespace lwr
