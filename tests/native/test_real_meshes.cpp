// Small reproductions of real meshes (CGAL's data set) whose remeshing grows without end unless
// the work is bounded by budgets that scale with the mesh; progress must be reported while a pass
// grows.
#include "mesh/orientation.h"
#include "mesh/primitives.h"
#include "remeshing/segment_remeshing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace lwr;

namespace {

//! CGAL's pipe.off: a tube (radii 0.1706 and 0.311, length 1 along y) of 40 sectors with vertices
//! at its two ends only, so that every wall triangle is a needle (1 long, 0.027 wide), and annular
//! caps.
MeshArrays skinny_pipe(int n = 40) {
    MeshArrays m;
    m.V.resize(4 * n, 3);
    const double radius[2] = {0.1706, 0.311};
    for (int end = 0; end < 2; ++end)
        for (int wall = 0; wall < 2; ++wall)
            for (int i = 0; i < n; ++i) {
                const double a = 2 * M_PI * i / n;
                m.V.row((2 * end + wall) * n + i) << radius[wall] * std::cos(a), end - 0.5, radius[wall] * std::sin(a);
            }
    auto at = [n](int end, int wall, int i) { return (2 * end + wall) * n + (i % n); };
    m.F.resize(8 * n, 3);
    int row = 0;
    for (int i = 0; i < n; ++i) {
        for (int wall = 0; wall < 2; ++wall) {  // the walls, end 0 to end 1
            m.F.row(row++) << at(0, wall, i), at(1, wall, i), at(1, wall, i + 1);
            m.F.row(row++) << at(0, wall, i), at(1, wall, i + 1), at(0, wall, i + 1);
        }
        for (int end = 0; end < 2; ++end) {  // the caps, inner to outer
            m.F.row(row++) << at(end, 0, i), at(end, 1, i), at(end, 1, i + 1);
            m.F.row(row++) << at(end, 0, i), at(end, 1, i + 1), at(end, 0, i + 1);
        }
    }
    orient_faces(m.F, static_cast<int>(m.V.rows()));
    return m;
}

//! CGAL's tetra_intersected_by_triangle.off: a tetrahedron and a separate sliver triangle
//! crossing it.
MeshArrays tetra_with_triangle() {
    MeshArrays m;
    m.V.resize(7, 3);
    m.V << 0, 0, 0.707107, 1, 1, 0.707107, 0, 1, 0, 1, 0, 0, 0.5, 0.5, 0.3, 0, 0, 0.3, 0, 0, 0.4;
    m.F.resize(5, 3);
    m.F << 1, 3, 0, 2, 1, 0, 3, 2, 0, 2, 3, 1, 4, 5, 6;
    return m;
}

SegmentRemeshReport run_defaults(const MeshArrays& in, SurfaceMesh& mesh) {
    mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions rar;
    rar.feature_angle_deg = kDefaultCreaseAngleDeg;
    return segment_remesh(mesh, rar, SmallAngleOptions{});
}

}  // namespace

// Split midpoints projected across the thin wall do not shorten the edges, so every sweep of a
// pass would quadruple them: splits stop at a vertex budget of the sizing field.
TEST(RealMeshes, SkinnyPipeFinishesWithBoundedGrowth) {
    const MeshArrays in = skinny_pipe();
    SurfaceMesh mesh;
    const SegmentRemeshReport r = run_defaults(in, mesh);
    EXPECT_EQ(r.remesh.iterations_done, 10);
    // The default length (the mean input edge, 0.39) covers the area (3.45) with about 30
    // vertices; the budget allows the field at its smallest, with headroom.
    EXPECT_LT(r.remesh.output_vertices, 30000);
    EXPECT_LT(mesh.n_faces(), 70000);
    EXPECT_GT(mesh.n_faces(), 0);
}

// Phase 2 would revisit thousands of needles pass after pass: its attempts are bounded.
TEST(RealMeshes, TetraIntersectedByTriangleFinishes) {
    const MeshArrays in = tetra_with_triangle();
    SurfaceMesh mesh;
    const SegmentRemeshReport r = run_defaults(in, mesh);
    EXPECT_EQ(r.remesh.iterations_done, 10);
    // The error control cannot meet the bound where the tetrahedron's vertices project onto the
    // triangle inside it; the budget (the field at its smallest) stops the growth.
    EXPECT_LT(r.remesh.output_vertices, 2000);
    EXPECT_GT(mesh.n_faces(), 0);
}

// The split sweep itself reports progress, so a cancel during a growing first pass is seen at once.
TEST(RealMeshes, ProgressReportedWithinTheFirstSplitPass) {
    const MeshArrays in = icosphere(5);  // 30k edges, all split at half the length
    SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
    RemeshOptions opt;
    opt.target_edge_length = 0.02;
    opt.max_error = std::numeric_limits<double>::infinity();
    int first_pass_calls = 0;
    opt.progress = [&](double f) {
        if (f == 0) ++first_pass_calls;
        return f == 0;  // cancel once the split pass of the first iteration is over
    };
    EXPECT_THROW(remesh(mesh, opt), Cancelled);
    EXPECT_GE(first_pass_calls, 5);
    EXPECT_TRUE(mesh.points() == in.V);  // cancelled: untouched
}
