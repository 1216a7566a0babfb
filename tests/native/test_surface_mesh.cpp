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

// Properties follow garbage_collection() because it keeps the live elements in their order.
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

TEST(SurfaceMeshProperties, AddGetRemove) {
    const MeshArrays g = grid(2, 2);
    SurfaceMesh m = SurfaceMesh::from_arrays(g.V, g.F);
    auto size = m.add_property<VertexProperty<double>>("v:size", 2.5);
    ASSERT_TRUE(size);
    EXPECT_EQ(static_cast<int>(size.vector().size()), m.vertices_size());
    for (int v = 0; v < m.vertices_size(); ++v) EXPECT_EQ(size[v], 2.5);
    size[3] = 7;
    EXPECT_EQ(m.get_property<VertexProperty<double>>("v:size")[3], 7);
    EXPECT_FALSE(m.get_property<VertexProperty<int>>("v:size")) << "the type is part of the lookup";
    EXPECT_FALSE(m.get_property<FaceProperty<double>>("v:size")) << "each element kind has its own names";
    EXPECT_THROW(m.add_property<VertexProperty<double>>("v:size"), std::logic_error);
    auto flag = m.add_property<EdgeProperty<uint8_t>>("e:flag");
    auto half = m.add_property<HalfedgeProperty<int>>("h:id", -1);
    EXPECT_EQ(static_cast<int>(flag.vector().size()), m.edges_size());
    EXPECT_EQ(static_cast<int>(half.vector().size()), m.halfedges_size());
    EXPECT_EQ(m.property_names(Element::Vertex), std::vector<std::string>{"v:size"});
    m.remove_property(size);
    EXPECT_FALSE(size);
    EXPECT_FALSE(m.get_property<VertexProperty<double>>("v:size"));
    EXPECT_TRUE(m.property_names(Element::Vertex).empty());
}

TEST(SurfaceMeshProperties, GrowWithSplitsAndCompactWithCollapses) {
    const MeshArrays in = icosphere(2);
    SurfaceMesh m = SurfaceMesh::from_arrays(in.V, in.F);
    auto vid = m.add_property<VertexProperty<int>>("v:id", -1);
    auto eid = m.add_property<EdgeProperty<int>>("e:id", -1);
    auto hid = m.add_property<HalfedgeProperty<int>>("h:id", -1);
    auto fid = m.add_property<FaceProperty<int>>("f:id", -1);
    for (int v = 0; v < m.vertices_size(); ++v) vid[v] = v;
    for (int e = 0; e < m.edges_size(); ++e) eid[e] = e;
    for (int h = 0; h < m.halfedges_size(); ++h) hid[h] = h;
    for (int f = 0; f < m.faces_size(); ++f) fid[f] = f;
    const int nv = m.vertices_size(), ne = m.edges_size();
    for (int e = 0; e < ne; e += 7)
        m.split(e, 0.5 * (m.position(m.to_vertex(2 * e)) + m.position(m.from_vertex(2 * e))));
    ASSERT_GT(m.vertices_size(), nv);
    EXPECT_EQ(static_cast<int>(vid.vector().size()), m.vertices_size());
    EXPECT_EQ(static_cast<int>(eid.vector().size()), m.edges_size());
    EXPECT_EQ(static_cast<int>(hid.vector().size()), m.halfedges_size());
    EXPECT_EQ(static_cast<int>(fid.vector().size()), m.faces_size());
    EXPECT_EQ(vid[m.vertices_size() - 1], -1) << "new elements take the default";
    EXPECT_EQ(fid[m.faces_size() - 1], -1);

    for (int e = 0; e < m.edges_size(); e += 5)
        if (!m.is_deleted_edge(e) && m.is_collapse_ok(2 * e)) m.collapse(2 * e);
    ASSERT_TRUE(m.has_garbage());
    // What each live element holds, in index order: garbage collection must keep it.
    auto live = [&](auto& prop, int n, auto deleted) {
        std::vector<int> out;
        for (int i = 0; i < n; ++i)
            if (!deleted(i)) out.push_back(prop[i]);
        return out;
    };
    const auto v_before = live(vid, m.vertices_size(), [&](int v) { return m.is_deleted_vertex(v); });
    const auto e_before = live(eid, m.edges_size(), [&](int e) { return m.is_deleted_edge(e); });
    const auto h_before = live(hid, m.halfedges_size(), [&](int h) { return m.is_deleted_edge(h / 2); });
    const auto f_before = live(fid, m.faces_size(), [&](int f) { return m.is_deleted_face(f); });
    m.garbage_collection();
    ASSERT_EQ(m.check_invariants(), "");
    EXPECT_EQ(vid.vector(), v_before);
    EXPECT_EQ(eid.vector(), e_before);
    EXPECT_EQ(hid.vector(), h_before);
    EXPECT_EQ(fid.vector(), f_before);
}

TEST(SurfaceMeshProperties, CopiesAndAssignmentsKeepHandlesToTheirOwnMesh) {
    const MeshArrays g = grid(3, 3);
    SurfaceMesh m = SurfaceMesh::from_arrays(g.V, g.F);
    auto w = m.add_property<VertexProperty<double>>("v:w", 1.0);
    w[0] = 5;
    SurfaceMesh copy = m;
    auto cw = copy.get_property<VertexProperty<double>>("v:w");
    ASSERT_TRUE(cw);
    EXPECT_EQ(cw[0], 5);
    cw[0] = 6;
    EXPECT_EQ(w[0], 5) << "a copy has its own values";

    // Assigning a copy (as a remesher does to drop spare capacity) keeps the handle valid.
    m.split(0, m.position(m.to_vertex(0)) * 0.5 + m.position(m.from_vertex(0)) * 0.5);
    w[m.vertices_size() - 1] = 9;
    m = SurfaceMesh(m);
    EXPECT_EQ(static_cast<int>(w.vector().size()), m.vertices_size());
    EXPECT_EQ(w[0], 5);
    EXPECT_EQ(w[m.vertices_size() - 1], 9);
    EXPECT_EQ(w.vector().capacity(), w.vector().size());
    m = copy;  // copy assignment: the values of copy, in the same array
    EXPECT_EQ(w[0], 6);
    EXPECT_EQ(static_cast<int>(w.vector().size()), m.vertices_size());

    // A mesh assigned from one without the property loses it; one with another type replaces it.
    auto only_here = m.add_property<FaceProperty<int>>("f:only");
    m = SurfaceMesh(copy);
    EXPECT_FALSE(m.get_property<FaceProperty<int>>("f:only"));
    EXPECT_EQ(m.get_property<VertexProperty<double>>("v:w")[0], 6);
    (void)only_here;
}
