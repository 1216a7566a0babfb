#include "curvature/curvature.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

namespace lwr {

namespace {

using Mat3 = Eigen::Matrix3d;

bool is_live_vertex(const SurfaceMesh& mesh, int v) { return !mesh.is_deleted_vertex(v) && !mesh.is_isolated(v); }

// Signed dihedral angle of an interior edge: angle between the two face normals, positive when
// the surface is convex there (the far corner of one face lies below the other face's plane).
double signed_dihedral_angle(const SurfaceMesh& mesh, int e) {
    const int h0 = SurfaceMesh::halfedge_of_edge(e, 0), h1 = SurfaceMesh::halfedge_of_edge(e, 1);
    const int f0 = mesh.face(h0), f1 = mesh.face(h1);
    const Vec3 n0 = mesh.face_normal(f0), n1 = mesh.face_normal(f1);
    const double angle = std::atan2(n0.cross(n1).norm(), n0.dot(n1));
    const Vec3 far0 = mesh.position(mesh.to_vertex(mesh.next(h0)));
    const double side = (far0 - mesh.position(mesh.to_vertex(h0))).dot(n1);
    return side > 0 ? -angle : angle;
}

// Tensor density per vertex over its one-ring B: edges inside B count fully, the link edges on
// the border of B half (the other half belongs to the face outside), divided by the area of B.
// Built from per-face sums (half of each edge's tensor to each of its faces).
void one_ring_tensors(const SurfaceMesh& mesh, std::vector<Mat3>& tensor, std::vector<double>& area) {
    std::vector<Mat3> face_tensor(mesh.faces_size(), Mat3::Zero());
    for (int e = 0; e < mesh.edges_size(); ++e) {
        if (mesh.is_deleted_edge(e) || mesh.is_border_edge(e)) continue;
        const int h = SurfaceMesh::halfedge_of_edge(e, 0);
        const Vec3 d = mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h));
        const double len = d.norm();
        if (len == 0) continue;
        const Vec3 u = d / len;
        const Mat3 t = (0.5 * signed_dihedral_angle(mesh, e) * len) * (u * u.transpose());
        face_tensor[mesh.face(h)] += t;
        face_tensor[mesh.face(SurfaceMesh::opposite(h))] += t;
    }
    tensor.assign(mesh.vertices_size(), Mat3::Zero());
    area.assign(mesh.vertices_size(), 0.0);
    std::vector<double> ring_area(mesh.vertices_size(), 0.0);
    for (int f = 0; f < mesh.faces_size(); ++f) {
        if (mesh.is_deleted_face(f)) continue;
        const double a = mesh.face_area(f);
        for (int v : mesh.face_vertices(f)) {
            tensor[v] += face_tensor[f];
            ring_area[v] += a;
            area[v] += a / 3.0;
        }
    }
    for (int v = 0; v < mesh.vertices_size(); ++v)
        tensor[v] = ring_area[v] > 0 ? Mat3(tensor[v] / ring_area[v]) : Mat3::Zero();
}

// Rounds of averaging the tensor densities over each closed one-ring, weighted by vertex area.
void smooth_tensors(const SurfaceMesh& mesh, std::vector<Mat3>& tensor, const std::vector<double>& area,
                    int iterations) {
    std::vector<Mat3> next(tensor.size());
    for (int it = 0; it < iterations; ++it) {
        for (int v = 0; v < mesh.vertices_size(); ++v) {
            if (!is_live_vertex(mesh, v)) {
                next[v] = Mat3::Zero();
                continue;
            }
            Mat3 sum = area[v] * tensor[v];
            double w = area[v];
            mesh.for_each_outgoing(v, [&](int h) {
                const int u = mesh.to_vertex(h);
                sum += area[u] * tensor[u];
                w += area[u];
            });
            next[v] = w > 0 ? Mat3(sum / w) : Mat3::Zero();
        }
        tensor.swap(next);
    }
}

}  // namespace

Curvature principal_curvatures(const SurfaceMesh& mesh, int smoothing_iterations) {
    if (smoothing_iterations < 0 || smoothing_iterations > 1000)
        throw std::invalid_argument("principal_curvatures: smoothing_iterations must be in [0, 1000], got " +
                                    std::to_string(smoothing_iterations));
    const int n = mesh.vertices_size();
    std::vector<Mat3> tensor;
    std::vector<double> area;
    one_ring_tensors(mesh, tensor, area);
    smooth_tensors(mesh, tensor, area, smoothing_iterations);

    Curvature c;
    c.k1 = Eigen::VectorXd::Zero(n);
    c.k2 = Eigen::VectorXd::Zero(n);
    c.d1.assign(n, Vec3::Zero());
    c.d2.assign(n, Vec3::Zero());
    for (int v = 0; v < n; ++v) {
        if (!is_live_vertex(mesh, v)) continue;
        const Vec3 normal = mesh.vertex_normal(v);
        if (normal.squaredNorm() == 0) continue;
        // Tangent frame, then the 2x2 restriction of the tensor to the tangent plane.
        const Vec3 t0 = normal.unitOrthogonal(), t1 = normal.cross(t0);
        Eigen::Matrix2d m;
        m << t0.dot(tensor[v] * t0), t0.dot(tensor[v] * t1), t1.dot(tensor[v] * t0), t1.dot(tensor[v] * t1);
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);  // ascending eigenvalues
        const Eigen::Vector2d small = eig.eigenvectors().col(0), large = eig.eigenvectors().col(1);
        // The normal cycle bends *across* an edge: the eigenvector of an eigenvalue is the
        // direction of the other principal curvature.
        c.k1[v] = eig.eigenvalues()[1];
        c.k2[v] = eig.eigenvalues()[0];
        c.d1[v] = (small[0] * t0 + small[1] * t1).normalized();
        c.d2[v] = (large[0] * t0 + large[1] * t1).normalized();
    }
    return c;
}

Eigen::VectorXd max_abs_curvature_one_ring(const SurfaceMesh& m) {
    const int n = m.vertices_size();
    std::vector<double> laplace_x(3 * n, 0.0), area(n, 0.0), angle_sum(n, 0.0);
    for (int f = 0; f < m.faces_size(); ++f) {
        if (m.is_deleted_face(f)) continue;
        const auto c = m.face_vertices(f);
        const double a = m.face_area(f);
        for (int i = 0; i < 3; ++i) {
            const int v = c[i], vj = c[(i + 1) % 3], vk = c[(i + 2) % 3];
            const Vec3 u = m.position(vj) - m.position(v), w = m.position(vk) - m.position(v);
            const double cr = u.cross(w).norm();
            area[v] += a / 3.0;
            angle_sum[v] += std::atan2(cr, u.dot(w));
            if (cr <= 0) continue;
            // cot of the angle at v weighs the opposite edge (vj, vk).
            const double cot = u.dot(w) / cr;
            const Vec3 d = m.position(vk) - m.position(vj);
            for (int k = 0; k < 3; ++k) {
                laplace_x[3 * vj + k] += 0.5 * cot * d[k];
                laplace_x[3 * vk + k] -= 0.5 * cot * d[k];
            }
        }
    }
    Eigen::VectorXd kappa = Eigen::VectorXd::Constant(n, -1.0);
    for (int v = 0; v < n; ++v) {
        if (m.is_deleted_vertex(v) || area[v] <= 0) continue;
        const Vec3 lap(laplace_x[3 * v], laplace_x[3 * v + 1], laplace_x[3 * v + 2]);
        const double H = 0.5 * lap.norm() / area[v];
        const double K = (2 * M_PI - angle_sum[v]) / area[v];
        kappa[v] = H + std::sqrt(std::max(H * H - K, 0.0));
    }
    return kappa;
}

}  // namespace lwr
