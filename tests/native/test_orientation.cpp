// orient_faces: the repair for inconsistent orientation restores what was flipped, keeps the
// majority per part, and refuses what cannot be oriented.
#include "mesh/orientation.h"
#include "mesh/primitives.h"
#include "mesh/surface_mesh.h"
#include "shared_meshes.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

namespace lwr {
namespace {

Faces flipped_rows(const Faces& F, const std::vector<int>& rows) {
    Faces G = F;
    for (int f : rows) std::swap(G(f, 1), G(f, 2));
    return G;
}

std::string message_of(Faces F, int n) {
    try {
        orient_faces(F, n);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(Orientation, ConsistentMeshesAreUnchanged) {
    for (const char* name : {"lion-head.off", "camel.off", "fandisk.off"}) {
        MeshArrays m;
        if (!test::load_shared_mesh(name, m)) continue;
        Faces F = m.F;
        const OrientReport r = orient_faces(F, static_cast<int>(m.V.rows()));
        EXPECT_EQ(r.flipped, 0) << name;
        EXPECT_EQ(r.parts, 1) << name;
        EXPECT_TRUE(F == m.F) << name;
    }
}

TEST(Orientation, RestoresAMinorityOfFlippedFaces) {
    const MeshArrays s = icosphere(3);
    std::mt19937 rng(3);
    std::vector<int> rows;
    for (int f = 0; f < s.F.rows(); ++f)
        if (rng() % 3 == 0) rows.push_back(f);
    Faces F = flipped_rows(s.F, rows);
    EXPECT_THROW(SurfaceMesh::from_arrays(s.V, F), std::invalid_argument);
    const OrientReport r = orient_faces(F, static_cast<int>(s.V.rows()));
    EXPECT_EQ(r.flipped, static_cast<int>(rows.size()));
    EXPECT_TRUE(F == s.F);
    EXPECT_EQ(SurfaceMesh::from_arrays(s.V, F).check_invariants(), "");
}

TEST(Orientation, KeepsTheMajorityOfEachPart) {
    // Two spheres: the first mostly reversed (so it ends up all reversed), the second mostly not.
    const MeshArrays a = icosphere(2);
    const int n = static_cast<int>(a.V.rows()), m = static_cast<int>(a.F.rows());
    Points V(2 * n, 3);
    V << a.V, a.V.rowwise() + Eigen::RowVector3d(3, 0, 0);
    Faces F(2 * m, 3);
    F << a.F, a.F.array() + n;
    std::vector<int> rows;
    for (int f = 0; f < m; ++f)
        if (f % 4 != 0) rows.push_back(f);                 // 3/4 of the first part
    for (int f = m; f < 2 * m; f += 4) rows.push_back(f);  // 1/4 of the second
    Faces G = flipped_rows(F, rows);
    const OrientReport r = orient_faces(G, 2 * n);
    EXPECT_EQ(r.parts, 2);
    EXPECT_EQ(r.flipped, m / 4 + m / 4);
    std::vector<int> first(m);
    for (int f = 0; f < m; ++f) first[f] = f;
    EXPECT_TRUE(G.topRows(m) == flipped_rows(F, first).topRows(m));  // all reversed
    EXPECT_TRUE(G.bottomRows(m) == F.bottomRows(m));
    EXPECT_EQ(SurfaceMesh::from_arrays(V, G).check_invariants(), "");
}

TEST(Orientation, RefusesWhatCannotBeOriented) {
    // A Moebius strip of 5 quads (10 triangles): the last quad joins the ends with a half twist.
    const int k = 5;
    Faces F(2 * k, 3);
    for (int i = 0; i < k; ++i) {
        const int a = 2 * i, b = 2 * i + 1;
        int c = 2 * (i + 1), d = 2 * (i + 1) + 1;
        if (i == k - 1) c = 1, d = 0;  // the twist
        F.row(2 * i) << a, b, d;
        F.row(2 * i + 1) << a, d, c;
    }
    EXPECT_NE(message_of(F, 2 * k).find("not orientable"), std::string::npos) << message_of(F, 2 * k);

    Faces fan(3, 3);
    fan << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    EXPECT_NE(message_of(fan, 5).find("edge (0, 1) is shared by 3 faces"), std::string::npos) << message_of(fan, 5);
    Faces bad(1, 3);
    bad << 0, 1, 7;
    EXPECT_NE(message_of(bad, 3).find("out of range"), std::string::npos);
    bad << 0, 1, 1;
    EXPECT_NE(message_of(bad, 3).find("repeats a vertex"), std::string::npos);
}

}  // namespace
}  // namespace lwr
