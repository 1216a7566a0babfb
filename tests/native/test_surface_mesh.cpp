#include "mesh/primitives.h"
#include "mesh/surface_mesh.h"

#include <gtest/gtest.h>

#include <random>

using namespace lwr;

namespace {

std::vector<std::pair<const char*, MeshArrays>> test_meshes() {
    return {{"icosphere", icosphere(2)},
            {"grid", grid(6, 5)},
            {"torus", torus(2.0, 0.7, 12, 8)},
            {"cylinder", cylinder(1.0, 2.0, 10, 4)},
            {"box", box(3)}};
}

int euler(const SurfaceMesh& m) { return m.n_vertices() - m.n_edges() + m.n_faces(); }

}  // namespace

TEST(SurfaceMesh, RoundTripsArrays) {
    for (const auto& [name, arrays] : test_meshes()) {
        SurfaceMesh m = SurfaceMesh::from_arrays(arrays.V, arrays.F);
        EXPECT_EQ(m.check_invariants(), "") << name;
        EXPECT_EQ(m.points(), arrays.V) << name;
        EXPECT_EQ(m.faces(), arrays.F) << name;
    }
}

TEST(SurfaceMesh, RejectsBadInput) {
    MeshArrays g = grid(2, 2);
    Faces bad = g.F;
    bad(0, 1) = 99;
    EXPECT_THROW(SurfaceMesh::from_arrays(g.V, bad), std::invalid_argument);
    bad = g.F;
    bad(1, 2) = bad(1, 0);
    EXPECT_THROW(SurfaceMesh::from_arrays(g.V, bad), std::invalid_argument);
    bad = g.F;
    std::swap(bad(2, 0), bad(2, 1));  // flipped orientation
    EXPECT_THROW(SurfaceMesh::from_arrays(g.V, bad), std::invalid_argument);

    // Two triangles sharing one vertex only: a bowtie.
    Points V(5, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
    Faces F(2, 3);
    F << 0, 1, 2, 0, 3, 4;
    try {
        SurfaceMesh::from_arrays(V, F);
        FAIL() << "bowtie accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("non-manifold vertex 0"), std::string::npos) << e.what();
    }
    // A triangle and its reverse: a two-face pillow.
    Points P(4, 3);
    P << 0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 4;
    Faces pillow(2, 3);
    pillow << 0, 2, 3, 0, 3, 2;
    EXPECT_THROW(SurfaceMesh::from_arrays(P, pillow), std::invalid_argument);
    // Three faces on one edge.
    Points W(5, 3);
    W << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
    Faces G(3, 3);
    G << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    EXPECT_THROW(SurfaceMesh::from_arrays(W, G), std::invalid_argument);
}

TEST(SurfaceMesh, RandomOperationsKeepInvariants) {
    for (const auto& [name, arrays] : test_meshes()) {
        SurfaceMesh m = SurfaceMesh::from_arrays(arrays.V, arrays.F);
        std::mt19937 rng(42);
        for (int f = 0; f < m.faces_size(); ++f) m.set_label(f, f % 3);
        for (int e = 0; e < m.edges_size(); e += 7) m.set_feature(e, true);
        const int chi = euler(m);
        int flips = 0, splits = 0, collapses = 0;
        for (int step = 0; step < 3000; ++step) {
            const int op = static_cast<int>(rng() % 10);
            const int e = static_cast<int>(rng() % m.edges_size());
            if (m.is_deleted_edge(e)) continue;
            if (op < 3) {
                if (!m.is_flip_ok(e)) continue;
                m.flip(e);
                ++flips;
            } else if (op < 6) {
                if (m.n_faces() > 4000) continue;
                const double t = std::uniform_real_distribution<double>(0.2, 0.8)(rng);
                const int h = SurfaceMesh::halfedge_of_edge(e, 0);
                const bool feature = m.is_feature(e);
                const Vec3 p = (1 - t) * m.position(m.from_vertex(h)) + t * m.position(m.to_vertex(h));
                const int v = m.split(e, p);
                ++splits;
                // Both halves of the split edge keep its constraint.
                int halves = 0;
                m.for_each_outgoing(v, [&](int g) { halves += m.is_feature(SurfaceMesh::edge(g)); });
                ASSERT_EQ(halves, feature ? 2 : 0) << name;
            } else if (op < 9) {
                const int h = SurfaceMesh::halfedge_of_edge(e, static_cast<int>(rng() % 2));
                if (!m.is_collapse_ok(h) || m.collapse_folds_over(h)) continue;
                m.collapse(h);
                ++collapses;
            } else {
                m.garbage_collection();
            }
            const std::string err = m.check_invariants(true);
            ASSERT_EQ(err, "") << name << " step " << step;
            ASSERT_EQ(euler(m), chi) << name << " step " << step;
        }
        EXPECT_GT(flips, 100) << name;
        EXPECT_GT(splits, 100) << name;
        EXPECT_GT(collapses, 100) << name;
        m.garbage_collection();
        EXPECT_EQ(m.check_invariants(true), "") << name;
        // The compact arrays describe the same mesh again.
        SurfaceMesh again = SurfaceMesh::from_arrays(m.points(), m.faces());
        EXPECT_EQ(again.check_invariants(), "") << name;
        EXPECT_EQ(again.n_faces(), m.n_faces()) << name;
    }
}

// The remesher's per-vertex arrays follow garbage_collection() by dropping deleted entries.
TEST(SurfaceMesh, GarbageCollectionKeepsTheOrderOfLiveElements) {
    const MeshArrays in = icosphere(3);
    SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
    for (int e = 0; e < m.edges_size(); e += 5)
        if (!m.is_deleted_edge(e) && m.is_collapse_ok(2 * e)) m.collapse(2 * e);
    ASSERT_TRUE(m.has_garbage());
    std::vector<Vec3> positions;
    for (int v = 0; v < m.vertices_size(); ++v)
        if (!m.is_deleted_vertex(v)) positions.push_back(m.position(v));
    const Faces faces = m.faces();
    m.garbage_collection();
    ASSERT_EQ(m.vertices_size(), static_cast<int>(positions.size()));
    for (int v = 0; v < m.vertices_size(); ++v) EXPECT_EQ(m.position(v), positions[v]) << "vertex " << v;
    EXPECT_EQ(m.faces(), faces);
}

TEST(SurfaceMesh, DeletesIsolatedVerticesOnly) {
    MeshArrays in = grid(3, 3);
    const int n = static_cast<int>(in.V.rows());
    in.V.conservativeResize(n + 1, 3);
    in.V.row(n) << 9, 9, 9;
    SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
    EXPECT_TRUE(m.is_isolated(n));
    EXPECT_EQ(m.delete_isolated_vertices(), 1);
    EXPECT_EQ(m.delete_isolated_vertices(), 0);
    m.garbage_collection();
    ASSERT_EQ(m.check_invariants(), "");
    EXPECT_EQ(m.n_vertices(), n);
    EXPECT_EQ(m.faces(), in.F);
}

TEST(SurfaceMesh, SplitKeepsLabelsAndBorder) {
    MeshArrays g = grid(1, 1);
    SurfaceMesh m = SurfaceMesh::from_arrays(g.V, g.F);
    m.set_label(0, 4);
    m.set_label(1, 9);
    // Split a border edge: one new face, border stays a loop.
    int border_edge = -1;
    for (int e = 0; e < m.edges_size(); ++e)
        if (m.is_border_edge(e)) border_edge = e;
    const int v = m.split(
        border_edge, 0.5 * (m.position(m.to_vertex(2 * border_edge)) + m.position(m.from_vertex(2 * border_edge))));
    EXPECT_EQ(m.n_faces(), 3);
    EXPECT_TRUE(m.is_border_vertex(v));
    EXPECT_EQ(m.check_invariants(true), "");
    const Labels L = m.labels();
    for (int i = 0; i < L.size(); ++i) EXPECT_TRUE(L[i] == 4 || L[i] == 9);
}

TEST(SurfaceMesh, LinkConditionRefusesPinch) {
    MeshArrays g = grid(2, 2);
    SurfaceMesh m = SurfaceMesh::from_arrays(g.V, g.F);
    // An interior edge joining two border vertices would pinch the square.
    for (int e = 0; e < m.edges_size(); ++e) {
        const int h = 2 * e;
        if (!m.is_border_edge(e) && m.is_border_vertex(m.from_vertex(h)) && m.is_border_vertex(m.to_vertex(h))) {
            EXPECT_FALSE(m.is_collapse_ok(h));
        }
    }
}
