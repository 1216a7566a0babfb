#include "curvature/curvature.h"
#include "mesh/primitives.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lwr;

namespace {

SurfaceMesh make(const MeshArrays& m) { return SurfaceMesh::from_arrays(m.V, m.F); }

void expect_frames_orthonormal(const SurfaceMesh& mesh, const Curvature& c, int v) {
    EXPECT_NEAR(c.d1[v].norm(), 1.0, 1e-9);
    EXPECT_NEAR(c.d2[v].norm(), 1.0, 1e-9);
    EXPECT_NEAR(c.d1[v].dot(c.d2[v]), 0.0, 1e-9);
    EXPECT_NEAR(c.d1[v].dot(mesh.vertex_normal(v)), 0.0, 1e-9);
    EXPECT_GE(c.k1[v], c.k2[v]);
}

}  // namespace

TEST(Curvature, SphereHasOneOverRadius) {
    MeshArrays s = icosphere(4);
    const double r = 2.5;
    s.V *= r;
    const SurfaceMesh mesh = make(s);
    const Curvature c = principal_curvatures(mesh);
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        EXPECT_NEAR(c.k1[v], 1 / r, 0.03 / r) << v;
        EXPECT_NEAR(c.k2[v], 1 / r, 0.03 / r) << v;
        expect_frames_orthonormal(mesh, c, v);
    }
}

TEST(Curvature, CylinderBendsAroundNotAlong) {
    const double r = 1.5, h = 3.0;
    const SurfaceMesh mesh = make(cylinder(r, h, 64, 20));
    const Curvature c = principal_curvatures(mesh);
    int tested = 0;
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        const Vec3 p = mesh.position(v);
        if (p.z() < 0.25 * h || p.z() > 0.75 * h) continue;  // away from the borders
        ++tested;
        EXPECT_NEAR(c.k1[v], 1 / r, 0.03 / r) << v;
        EXPECT_NEAR(c.k2[v], 0.0, 0.03 / r) << v;
        const Vec3 around = Vec3(-p.y(), p.x(), 0).normalized();
        EXPECT_GT(std::abs(c.d1[v].dot(around)), 0.99) << v;
        EXPECT_GT(std::abs(c.d2[v].z()), 0.99) << v;
        expect_frames_orthonormal(mesh, c, v);
    }
    EXPECT_GT(tested, 100);
}

TEST(Curvature, InsideOfCylinderIsNegative) {
    MeshArrays m = cylinder(1.0, 3.0, 64, 20);
    m.F.col(1).swap(m.F.col(2));  // normals point inwards: the surface is concave
    const SurfaceMesh mesh = make(m);
    const Curvature c = principal_curvatures(mesh);
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        const Vec3 p = mesh.position(v);
        if (p.z() < 0.75 || p.z() > 2.25) continue;
        EXPECT_NEAR(c.k1[v], 0.0, 0.03) << v;
        EXPECT_NEAR(c.k2[v], -1.0, 0.03) << v;
        EXPECT_GT(std::abs(c.d1[v].z()), 0.99) << v;
    }
}

TEST(Curvature, TorusMatchesKnownValues) {
    const double R = 3.0, r = 1.0;
    const SurfaceMesh mesh = make(torus(R, r, 120, 48));
    const Curvature c = principal_curvatures(mesh);
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        const Vec3 p = mesh.position(v);
        const double rho = std::hypot(p.x(), p.y());
        const double cos_phi = (rho - R) / r;  // +1 on the outer equator
        EXPECT_NEAR(c.k1[v], 1 / r, 0.04 / r) << v;
        EXPECT_NEAR(c.k2[v], cos_phi / (R + r * cos_phi), 0.04 / r) << v;
        const Vec3 azimuth = Vec3(-p.y(), p.x(), 0).normalized();
        EXPECT_GT(std::abs(c.d2[v].dot(azimuth)), 0.98) << v;
        expect_frames_orthonormal(mesh, c, v);
    }
}

TEST(Curvature, IsolatedVertexGetsZeros) {
    MeshArrays m = icosphere(2);
    m.V.conservativeResize(m.V.rows() + 1, 3);
    m.V.row(m.V.rows() - 1) << 5, 5, 5;
    const SurfaceMesh mesh = make(m);
    const Curvature c = principal_curvatures(mesh);
    const int v = mesh.vertices_size() - 1;
    EXPECT_EQ(c.k1[v], 0.0);
    EXPECT_EQ(c.k2[v], 0.0);
    EXPECT_EQ(c.d1[v], Vec3::Zero());
    EXPECT_EQ(c.k1.size(), mesh.vertices_size());
    EXPECT_GT(c.k1[0], 0.9);
    EXPECT_THROW(principal_curvatures(mesh, -1), std::invalid_argument);
}
