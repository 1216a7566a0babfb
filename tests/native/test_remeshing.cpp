#include "io/mesh_io.h"
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "mesh/primitives.h"
#include "remeshing/remeshing.h"
#include "spatial/aabb_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>

using namespace lwr;

namespace {

std::string mesh_path(const std::string& name) { return std::string(LWR_MESH_DIR) + "/" + name; }

bool exists(const std::string& path) { return std::ifstream(path).good(); }

MeshArrays scaled(MeshArrays m, const Vec3& s) {
    for (int i = 0; i < m.V.rows(); ++i) m.V.row(i) = m.V.row(i).cwiseProduct(s.transpose());
    return m;
}

// Number of connected components (across shared edges) of the faces carrying `label`.
int label_components(const SurfaceMesh& m, int label) {
    std::vector<int> seen(m.faces_size(), 0);
    int components = 0;
    for (int f0 = 0; f0 < m.faces_size(); ++f0) {
        if (m.is_deleted_face(f0) || m.label(f0) != label || seen[f0]) continue;
        ++components;
        std::vector<int> stack{f0};
        seen[f0] = 1;
        while (!stack.empty()) {
            const int f = stack.back();
            stack.pop_back();
            int h = m.halfedge_of_face(f);
            for (int i = 0; i < 3; ++i, h = m.next(h)) {
                const int g = m.face(SurfaceMesh::opposite(h));
                if (g >= 0 && !seen[g] && m.label(g) == label) seen[g] = 1, stack.push_back(g);
            }
        }
    }
    return components;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double mx = 0, my = 0;
    for (size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
    double sxy = 0, sxx = 0, syy = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / std::sqrt(sxx * syy);
}

}  // namespace

TEST(Remeshing, LionHeadUniformBeatsPaperRar) {
    const std::string path = mesh_path("lion-head.off");
    if (!exists(path)) GTEST_SKIP() << path << " not present";
    const MeshArrays in = read_mesh(path);
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions opt;
    opt.target_vertices = 8356;
    const RemeshReport rep = remesh(mesh, opt);
    ASSERT_EQ(mesh.check_invariants(), "");
    const Points V = mesh.points();
    const Faces F = mesh.faces();
    const QualityReport q = quality(V, F);
    const double hd = hausdorff_percent(in.V, in.F, V, F);
    std::printf("lion-head RAR: %d vertices, L=%.5f, Qmin %.3f Qavg %.4f min %.2f max %.2f <30 %.3f%% "
                "ARmax %.3f reg %.1f%% Hausdorff %.3f%%, %.3f s\n",
                q.vertices, rep.target_edge_length, q.q_min, q.q_avg, q.angle_min, q.angle_max,
                q.small_angle_percent, q.ar_max, q.regular_percent, hd, rep.seconds);
    EXPECT_NEAR(q.vertices, 8356, 0.02 * 8356);
    // The paper's RAR row of Table 2 (lion head).
    EXPECT_GE(q.q_min, 0.439);
    EXPECT_GE(q.q_avg, 0.8667);
    EXPECT_GE(q.angle_min, 21.61);
    EXPECT_LE(q.angle_max, 119.87);
    EXPECT_LE(q.small_angle_percent, 0.29);
    EXPECT_LE(q.ar_max, 2.27);
    EXPECT_LE(hd, 0.5);
    EXPECT_EQ(rep.iterations_done, 10);
    EXPECT_NEAR(rep.min_angle, q.angle_min, 1e-9);
}
