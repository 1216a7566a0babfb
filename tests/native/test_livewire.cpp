#include "livewire/livewire.h"
#include "livewire/metric.h"
#include "measures/quality.h"
#include "mesh/parallel.h"
#include "mesh/primitives.h"
#include "shared_meshes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <thread>

using namespace lwr;

namespace {

// Faces a curve point lies on (the one or two faces of its edge, or those around its vertex).
std::set<int> faces_of(const SurfaceMesh& mesh, const CurvePoint& p) {
    std::set<int> faces;
    if (p.on_vertex()) {
        mesh.for_each_face_of_vertex(p.vertex, [&](int f) { faces.insert(f); });
    } else {
        const int h = mesh.find_halfedge(p.edge_v0, p.edge_v1);
        for (int hh : {h, SurfaceMesh::opposite(h)})
            if (h >= 0 && !mesh.is_border_halfedge(hh)) faces.insert(mesh.face(hh));
    }
    return faces;
}

// Everything a Curve promises: points where they say they are, consecutive points on one face,
// control points at the control vertices.
void expect_valid_curve(const LiveWire& lw, const Curve& c, const std::vector<int>& controls) {
    const SurfaceMesh& mesh = lw.mesh();
    ASSERT_FALSE(c.points.empty());
    for (const CurvePoint& p : c.points) {
        if (p.on_vertex()) {
            EXPECT_EQ(p.edge_v0, -1);
            EXPECT_EQ(p.position, mesh.position(p.vertex));
        } else {
            EXPECT_LT(p.edge_v0, p.edge_v1);
            EXPECT_GE(mesh.find_halfedge(p.edge_v0, p.edge_v1), 0);
            EXPECT_GT(p.t, 0.0);
            EXPECT_LT(p.t, 1.0);
            const Vec3 q = (1 - p.t) * mesh.position(p.edge_v0) + p.t * mesh.position(p.edge_v1);
            EXPECT_LT((q - p.position).norm(), 1e-12);
        }
    }
    const size_t n = c.points.size();
    for (size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i) {
        const std::set<int> a = faces_of(mesh, c.points[i]), b = faces_of(mesh, c.points[(i + 1) % n]);
        bool shared = false;
        for (int f : a) shared = shared || b.count(f);
        EXPECT_TRUE(shared) << "points " << i << " and " << i + 1 << " share no face";
    }
    ASSERT_EQ(c.control_points.size(), controls.size());
    for (size_t i = 0; i < controls.size(); ++i) {
        ASSERT_LT(c.control_points[i], static_cast<int>(n));
        EXPECT_EQ(c.points[c.control_points[i]].vertex, controls[i]);
        if (i > 0) {
            EXPECT_GT(c.control_points[i], c.control_points[i - 1]);
        }
    }
}

int nearest_vertex(const Points& V, const Vec3& q) {
    int best = 0;
    for (int v = 1; v < V.rows(); ++v)
        if ((V.row(v).transpose() - q).squaredNorm() < (V.row(best).transpose() - q).squaredNorm()) best = v;
    return best;
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * ab)).norm();
}

double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& line) {
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < line.size(); ++i) d = std::min(d, distance_to_segment(p, line[i], line[i + 1]));
    return d;
}

LiveWireOptions isotropic() {
    LiveWireOptions o;
    o.metric = LiveWireOptions::Metric::Isotropic;
    return o;
}

}  // namespace

TEST(LiveWire, IsotropicFollowsGreatCircle) {
    const MeshArrays s = icosphere(5);
    const LiveWire lw(s.V, s.F, isotropic());
    const std::vector<std::pair<Vec3, Vec3>> pairs = {
        {{1, 0, 0}, {0, 0.6, 0.8}}, {{0.3, -0.9, 0.2}, {-0.5, 0.1, -0.8}}, {{0, 0, 1}, {0.9, 0.3, -0.2}}};
    for (const auto& [qa, qb] : pairs) {
        const int a = nearest_vertex(s.V, qa.normalized()), b = nearest_vertex(s.V, qb.normalized());
        const Curve c = lw.trace({a, b}, false);
        expect_valid_curve(lw, c, {a, b});
        const double great_circle = std::acos(s.V.row(a).dot(s.V.row(b)));
        EXPECT_NEAR(curve_length(c) / great_circle, 1.0, 0.01) << a << " " << b;
    }
}

// A flat mesh has a zero-extent axis (the vertex order's Morton scale once became 0 * inf there,
// found by fuzz_segment under UBSan); the straight path across it stays straight.
TEST(LiveWire, FlatGridTracesStraight) {
    const MeshArrays g = grid(8, 8);
    const LiveWire lw(g.V, g.F, isotropic());
    const int a = 0, b = static_cast<int>(g.V.rows()) - 1;
    const Curve c = lw.trace({a, b}, false);
    expect_valid_curve(lw, c, {a, b});
    EXPECT_NEAR(curve_length(c) / (g.V.row(a) - g.V.row(b)).norm(), 1.0, 0.02);
}

TEST(LiveWire, AnisotropicFollowsBoxCrease) {
    const MeshArrays b = box(8);
    const LiveWire lw(b.V, b.F);
    const int a = nearest_vertex(b.V, {-0.75, -1, 1}), c = nearest_vertex(b.V, {0.75, -1, 1});
    const Curve curve = lw.trace({a, c});
    expect_valid_curve(lw, curve, {a, c});
    const double tol = 0.05 * mean_edge_length(lw.mesh());
    for (const CurvePoint& p : curve.points) EXPECT_LT(distance_to_segment(p.position, b.V.row(a), b.V.row(c)), tol);
}

// Between points on either side of a crease, the anisotropic wire runs along the crease (cheap
// there) where the isotropic one cuts straight across.
TEST(LiveWire, AnisotropicHugsCheapDirection) {
    const MeshArrays b = box(16);
    const int a = nearest_vertex(b.V, {-0.75, -0.875, 1}), c = nearest_vertex(b.V, {0.75, -1, 0.875});
    const Vec3 c0(-1, -1, 1), c1(1, -1, 1);
    auto length_near_crease = [&](const Curve& curve) {
        double len = 0;
        for (size_t i = 0; i + 1 < curve.points.size(); ++i) {
            const Vec3 p = curve.points[i].position, q = curve.points[i + 1].position;
            if (distance_to_segment(0.5 * (p + q), c0, c1) < 0.02) len += (q - p).norm();
        }
        return len;
    };
    const LiveWire aniso(b.V, b.F), iso(b.V, b.F, isotropic());
    const Curve ca = aniso.trace({a, c}), ci = iso.trace({a, c});
    expect_valid_curve(aniso, ca, {a, c});
    const double along_a = length_near_crease(ca), along_i = length_near_crease(ci);
    std::printf("length along the crease: anisotropic %.3f, isotropic %.3f (of %.3f apart)\n", along_a, along_i,
                (b.V.row(a) - b.V.row(c)).norm());
    EXPECT_GT(along_a, 0.5);
    EXPECT_LT(along_i, 0.5 * along_a);
}

TEST(LiveWire, AnisotropicFollowsFandiskCrease) {
    MeshArrays m;
    if (!lwr::test::load_shared_mesh("fandisk.off", m)) GTEST_SKIP() << "fandisk.off not readable";
    const LiveWire lw(m.V, m.F);
    const SurfaceMesh& mesh = lw.mesh();
    // Crease edges: dihedral angle above 30 degrees.
    std::vector<std::vector<int>> crease_next(mesh.vertices_size());
    for (int e = 0; e < mesh.edges_size(); ++e) {
        if (mesh.is_border_edge(e)) continue;
        const int h = 2 * e;
        if (mesh.face_normal(mesh.face(h)).dot(mesh.face_normal(mesh.face(h ^ 1))) > std::cos(M_PI / 6)) continue;
        crease_next[mesh.from_vertex(h)].push_back(mesh.to_vertex(h));
        crease_next[mesh.to_vertex(h)].push_back(mesh.from_vertex(h));
    }
    // The longest chain of crease vertices of crease valence 2, between two corners.
    std::vector<int> best;
    std::vector<char> seen(mesh.vertices_size(), 0);
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        if (crease_next[v].size() == 2 || crease_next[v].empty()) continue;
        for (int first : crease_next[v]) {
            std::vector<int> chain = {v};
            int prev = v, cur = first;
            while (crease_next[cur].size() == 2 && !seen[cur] && chain.size() < 10000) {
                seen[cur] = 1;
                chain.push_back(cur);
                const int nxt = crease_next[cur][0] == prev ? crease_next[cur][1] : crease_next[cur][0];
                prev = cur;
                cur = nxt;
            }
            if (chain.size() > best.size()) best = chain;
        }
    }
    ASSERT_GT(best.size(), 12u);
    const int a = best[best.size() / 6], c = best[best.size() - 1 - best.size() / 6];
    std::vector<Vec3> line;
    for (int v : best) line.push_back(mesh.position(v));
    const Curve curve = lw.trace({a, c});
    expect_valid_curve(lw, curve, {a, c});
    const double tol = 0.1 * mean_edge_length(mesh);
    double worst = 0;
    for (const CurvePoint& p : curve.points) worst = std::max(worst, distance_to_polyline(p.position, line));
    const Curve iso = LiveWire(m.V, m.F, isotropic()).trace({a, c});
    double worst_iso = 0;
    for (const CurvePoint& p : iso.points) worst_iso = std::max(worst_iso, distance_to_polyline(p.position, line));
    std::printf("fandisk crease of %zu vertices: farthest point %.4f anisotropic, %.4f isotropic (mean edge %.4f)\n",
                best.size(), worst, worst_iso, mean_edge_length(mesh));
    EXPECT_LT(worst, tol);
}

TEST(LiveWire, ClosedCurveReturnsToStart) {
    const MeshArrays t = torus(2.0, 0.7, 40, 20);
    const LiveWire lw(t.V, t.F);
    const std::vector<int> controls = {nearest_vertex(t.V, {2.7, 0, 0}), nearest_vertex(t.V, {0, 2.7, 0}),
                                       nearest_vertex(t.V, {-2.7, 0, 0}), nearest_vertex(t.V, {0, -2.7, 0})};
    const Curve c = lw.trace(controls, true);
    EXPECT_TRUE(c.closed);
    expect_valid_curve(lw, c, controls);
    EXPECT_NE(c.points.back().vertex, controls[0]);  // the start is not repeated
    // The outer equator is a ridge: the loop stays on it.
    for (const CurvePoint& p : c.points) EXPECT_NEAR(std::hypot(p.position.x(), p.position.y()), 2.7, 0.02);
}

TEST(LiveWire, BorderAndCrossingCurves) {
    const MeshArrays g = grid(12, 12);
    const LiveWire lw(g.V, g.F);
    const int c00 = nearest_vertex(g.V, {0, 0, 0}), c10 = nearest_vertex(g.V, {1, 0, 0});
    const int c11 = nearest_vertex(g.V, {1, 1, 0}), c01 = nearest_vertex(g.V, {0, 1, 0});
    const Curve border = lw.trace({c00, c10, c11});
    expect_valid_curve(lw, border, {c00, c10, c11});
    for (const CurvePoint& p : border.points) EXPECT_TRUE(p.position.y() < 1e-12 || p.position.x() > 1 - 1e-12);
    // Diagonals cross each other; each is straight on the flat grid.
    for (const auto& [a, b] : std::vector<std::pair<int, int>>{{c00, c11}, {c10, c01}}) {
        const Curve d = lw.trace({a, b});
        expect_valid_curve(lw, d, {a, b});
        EXPECT_NEAR(curve_length(d), std::sqrt(2.0), 0.01 * std::sqrt(2.0));
    }
}

TEST(LiveWire, SeedThenPathToMatchesTrace) {
    const MeshArrays t = torus(2.0, 0.7, 40, 20);
    LiveWire lw(t.V, t.F);
    EXPECT_EQ(lw.seed_vertex(), -1);
    EXPECT_THROW(lw.path_to(3), std::invalid_argument);
    EXPECT_THROW(lw.path_to_if_final(3), std::invalid_argument);
    lw.seed(5);
    EXPECT_EQ(lw.seed_vertex(), 5);
    for (int w : {17, 200, 433}) {
        const Curve p = lw.path_to(w), q = lw.trace({5, w});
        expect_valid_curve(lw, p, {5, w});
        EXPECT_NEAR(curve_length(p), curve_length(q), 1e-9);
    }
    const Curve self = lw.path_to(5);
    ASSERT_EQ(self.points.size(), 1u);
    EXPECT_EQ(self.points[0].vertex, 5);
}

bool same_points(const Curve& a, const Curve& b) {
    if (a.points.size() != b.points.size()) return false;
    for (size_t i = 0; i < a.points.size(); ++i)
        if (a.points[i].position != b.points[i].position || a.points[i].vertex != b.points[i].vertex) return false;
    return true;
}

// A seed's paths are read while it runs (the tool draws the live path from the nearest vertices
// on): what path_to_if_final gives then, and what a waiting path_to gives, is the complete
// propagation's path, point for point.
TEST(LiveWire, PathsReadDuringSeedAreThoseOfTheCompleteSeed) {
    const MeshArrays m = icosphere(5);
    LiveWire lw(m.V, m.F);
    const int n = static_cast<int>(m.V.rows());
    std::vector<int> targets;
    for (int w = 1; w < n; w += 97) targets.push_back(w);
    int read_during = 0;
    for (int attempt = 0; attempt < 20 && read_during == 0; ++attempt) {
        const int seed = (attempt * 7919) % n;
        std::atomic<bool> seeding{true};
        std::map<int, Curve> early;
        Curve waited;
        std::thread reader([&] {
            while (lw.seed_vertex() != seed) std::this_thread::yield();
            waited = lw.path_to(targets.back());
            std::set<int> pending;
            while (seeding)
                for (int w : targets)
                    if (!early.count(w) && seeding) {
                        if (std::optional<Curve> c = lw.path_to_if_final(w)) {
                            early.emplace(w, *c);
                            read_during += static_cast<int>(pending.count(w));  // not final, then final
                        } else {
                            pending.insert(w);
                        }
                    }
        });
        lw.seed(seed);
        seeding = false;
        reader.join();
        EXPECT_TRUE(same_points(waited, lw.path_to(targets.back())));
        for (const auto& [w, c] : early) {
            EXPECT_EQ(c.points.front().vertex, seed);
            EXPECT_TRUE(same_points(c, lw.path_to(w))) << "seed " << seed << " -> " << w;
        }
    }
    EXPECT_GT(read_during, 0) << "no path became final while the reader watched";
    // After seed() every path is final.
    for (int w : targets) EXPECT_TRUE(lw.path_to_if_final(w).has_value());
}

// The two variants propagate on threads of their own; the thread setting changes nothing.
TEST(LiveWire, PathsDoNotDependOnTheThreadCount) {
    const MeshArrays m = torus(2.0, 0.7, 60, 30);
    LiveWire lw(m.V, m.F);
    std::vector<Curve> paths[2];
    for (int run = 0; run < 2; ++run) {
        set_max_threads(run == 0 ? 1 : 0);
        lw.seed(11);
        for (int w = 0; w < m.V.rows(); w += 37) paths[run].push_back(lw.path_to(w));
    }
    set_max_threads(0);
    for (size_t i = 0; i < paths[0].size(); ++i) EXPECT_TRUE(same_points(paths[0][i], paths[1][i])) << i;
}

TEST(LiveWire, RejectsBadInput) {
    // Two separate triangles plus an unused vertex.
    Points V(7, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0, 9, 9, 9;
    Faces F(2, 3);
    F << 0, 1, 2, 3, 4, 5;
    const LiveWire lw(V, F);
    auto message = [&](const std::vector<int>& c, bool closed) {
        try {
            lw.trace(c, closed);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message({0}, false).find("at least two"), std::string::npos);
    EXPECT_NE(message({0, 7}, false).find("out of range"), std::string::npos);
    EXPECT_NE(message({0, -1}, false).find("out of range"), std::string::npos);
    EXPECT_NE(message({0, 6}, false).find("no face"), std::string::npos);
    EXPECT_NE(message({0, 1, 1}, false).find("both vertex 1"), std::string::npos);
    EXPECT_NE(message({0, 1, 0}, true).find("both vertex 0"), std::string::npos);
    EXPECT_EQ(message({0, 3}, false), "control vertices 0 and 3 lie in different parts of the mesh");
    EXPECT_NE(message({0, 1}, true).find("at least 3 distinct"), std::string::npos);
    EXPECT_EQ(message({0, 1, 2}, true), "no error");
    EXPECT_THROW(LiveWire(V, Faces(0, 3)), std::invalid_argument);
    Faces bad = F;
    bad(1, 2) = 99;
    EXPECT_THROW(LiveWire(V, bad), std::invalid_argument);
    Points nan = V;
    nan(0, 0) = std::nan("");
    EXPECT_THROW(LiveWire(nan, F), std::invalid_argument);
    LiveWireOptions o;
    o.steiner_points = -1;
    EXPECT_THROW(LiveWire(V, F, o), std::invalid_argument);
    o = {};
    o.alpha = 0.5;
    EXPECT_THROW(LiveWire(V, F, o), std::invalid_argument);
    LiveWire seeded(V, F);
    EXPECT_THROW(seeded.seed(6), std::invalid_argument);
    seeded.seed(0);
    EXPECT_THROW(seeded.path_to(4), std::invalid_argument);
    EXPECT_THROW(seeded.path_to(70), std::invalid_argument);
}

// On a cylinder the "max" variant makes steps around the axis (along d1) cost 1/alpha of their
// length and steps along the axis their full length; "min" the other way round.
TEST(LiveWireMetric, CylinderFavoursThePrincipalDirections) {
    const MeshArrays m = cylinder(1.0, 3.0, 64, 20);
    const SurfaceMesh mesh = SurfaceMesh::from_arrays(m.V, m.F);
    const Curvature c = principal_curvatures(mesh);
    const double alpha = 10;
    const MetricField max = anisotropic_metric(c, PrincipalDirection::Max, alpha);
    const MetricField min = anisotropic_metric(c, PrincipalDirection::Min, alpha);
    const MetricField iso;
    int tested = 0;
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        const Vec3 p = mesh.position(v);
        if (p.z() < 0.75 || p.z() > 2.25) continue;
        ++tested;
        const MetricSite at{v, v, 0.0};
        const Vec3 around = 0.01 * Vec3(-p.y(), p.x(), 0).normalized(), up(0, 0, 0.01);
        EXPECT_NEAR(step_cost(max, at, at, around) / 0.01, 1 / alpha, 0.02) << v;
        EXPECT_NEAR(step_cost(max, at, at, up) / 0.01, 1.0, 0.01) << v;
        EXPECT_NEAR(step_cost(min, at, at, up) / 0.01, 1 / alpha, 0.02) << v;
        EXPECT_NEAR(step_cost(min, at, at, around) / 0.01, 1.0, 0.01) << v;
        EXPECT_DOUBLE_EQ(step_cost(iso, at, at, up), 0.01);
    }
    EXPECT_GT(tested, 100);
    // Inside an edge the tensor is interpolated: halfway between two vertices, halfway costs.
    const int a = 0, b = mesh.to_vertex(mesh.halfedge_of_vertex(0));
    const Vec3 e = 0.01 * c.d1[a];
    const double ca = step_cost(max, {a, a, 0.0}, {a, a, 0.0}, e);
    const double mid = std::sqrt(metric_squared_norm(max, {a, b, 0.5}, e));
    const double cb = std::sqrt(metric_squared_norm(max, {b, b, 0.0}, e));
    EXPECT_NEAR(mid * mid, 0.5 * (ca * ca + cb * cb), 1e-12);
    EXPECT_THROW(anisotropic_metric(c, PrincipalDirection::Max, 0.5), std::invalid_argument);
}

TEST(LiveWire, WorksWithoutSteinerPoints) {
    const MeshArrays g = grid(6, 6);
    LiveWireOptions o = isotropic();
    o.steiner_points = 0;
    const LiveWire lw(g.V, g.F, o);
    const int a = nearest_vertex(g.V, {0, 0, 0}), b = nearest_vertex(g.V, {1, 0.5, 0});
    const Curve c = lw.trace({a, b});
    expect_valid_curve(lw, c, {a, b});
    for (const CurvePoint& p : c.points) EXPECT_TRUE(p.on_vertex());
}

namespace {

// The Steiner graph written out arc by arc (the definition in livewire.h: vertices and k points
// per edge, joined across every face except along one edge, and consecutive along each edge),
// with double step costs and a plain Dijkstra: what the live-wire's implicit graph must match.
struct ReferenceGraph {
    std::vector<MetricSite> site;
    std::vector<Vec3> position;
    std::vector<std::vector<std::pair<int, double>>> arcs;

    ReferenceGraph(const SurfaceMesh& mesh, int k, const MetricField& field) {
        for (int v = 0; v < mesh.vertices_size(); ++v) add({v, v, 0.0}, mesh.position(v));
        std::map<std::pair<int, int>, std::vector<int>> edge_nodes;  // vertex, points, vertex
        for (int e = 0; e < mesh.edges_size(); ++e) {
            const int a = std::min(mesh.from_vertex(2 * e), mesh.to_vertex(2 * e));
            const int b = std::max(mesh.from_vertex(2 * e), mesh.to_vertex(2 * e));
            std::vector<int>& nodes = edge_nodes[{a, b}];
            nodes.push_back(a);
            for (int j = 0; j < k; ++j) {
                const double t = double(j + 1) / (k + 1);
                nodes.push_back(add({a, b, t}, (1 - t) * mesh.position(a) + t * mesh.position(b)));
            }
            nodes.push_back(b);
            for (size_t j = 0; j + 1 < nodes.size(); ++j) join(nodes[j], nodes[j + 1], field);
        }
        for (int f = 0; f < mesh.faces_size(); ++f) {
            const auto fv = mesh.face_vertices(f);
            std::vector<std::vector<int>> inside(3);  // points inside edge i (corner i to i + 1)
            for (int i = 0; i < 3; ++i) {
                const std::vector<int>& nodes =
                    edge_nodes.at({std::min(fv[i], fv[(i + 1) % 3]), std::max(fv[i], fv[(i + 1) % 3])});
                inside[i].assign(nodes.begin() + 1, nodes.end() - 1);
            }
            for (int i = 0; i < 3; ++i) {
                for (int x : inside[i]) join(fv[(i + 2) % 3], x, field);
                for (int j = i + 1; j < 3; ++j)
                    for (int x : inside[i])
                        for (int y : inside[j]) join(x, y, field);
            }
        }
    }
    int add(const MetricSite& s, const Vec3& p) {
        site.push_back(s);
        position.push_back(p);
        arcs.emplace_back();
        return static_cast<int>(site.size()) - 1;
    }
    void join(int a, int b, const MetricField& field) {
        const double c = step_cost(field, site[a], site[b], position[b] - position[a]);
        arcs[a].push_back({b, c});
        arcs[b].push_back({a, c});
    }
    double distance(int from, int to) const {
        std::vector<double> dist(site.size(), std::numeric_limits<double>::infinity());
        std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> queue;
        dist[from] = 0;
        queue.push({0.0, from});
        while (!queue.empty()) {
            const auto [d, u] = queue.top();
            queue.pop();
            if (u == to) return d;
            if (d > dist[u]) continue;
            for (const auto& [v, c] : arcs[u])
                if (d + c < dist[v]) {
                    dist[v] = d + c;
                    queue.push({dist[v], v});
                }
        }
        return dist[to];
    }
};

// Cost of a traced curve under one metric field.
double curve_cost(const Curve& c, const MetricField& field) {
    auto site = [](const CurvePoint& p) {
        return p.on_vertex() ? MetricSite{p.vertex, p.vertex, 0.0} : MetricSite{p.edge_v0, p.edge_v1, p.t};
    };
    double cost = 0;
    for (size_t i = 0; i + 1 < c.points.size(); ++i)
        cost +=
            step_cost(field, site(c.points[i]), site(c.points[i + 1]), c.points[i + 1].position - c.points[i].position);
    return cost;
}

}  // namespace

// The implicit graph and float search give the shortest paths of the graph as defined: a traced
// piece costs what a double Dijkstra on the explicit graph finds, under the variant it took.
// On an open cylinder (borders) and a box (creases), for several Steiner point counts (the
// search relaxes the points of an edge four at a time).
TEST(LiveWire, TracesAreShortestPathsOfTheSteinerGraph) {
    for (const MeshArrays& m : {cylinder(1.0, 2.0, 16, 6), box(4)}) {
        const SurfaceMesh mesh = SurfaceMesh::from_arrays(m.V, m.F);
        const Curvature c = principal_curvatures(mesh);
        const std::vector<MetricField> fields = {anisotropic_metric(c, PrincipalDirection::Max),
                                                 anisotropic_metric(c, PrincipalDirection::Min)};
        for (int k : {0, 1, 3, 5}) {  // 5: more points on an edge than one group of four
            LiveWireOptions o;
            o.steiner_points = k;
            const LiveWire lw(m.V, m.F, o);
            std::vector<ReferenceGraph> reference;
            for (const MetricField& f : fields) reference.emplace_back(mesh, k, f);
            const int n = mesh.vertices_size();
            for (const auto& [a, b] : std::vector<std::pair<int, int>>{{0, n - 1}, {3, n / 2}, {n / 3, 2 * n / 3}}) {
                const Curve curve = lw.trace({a, b});
                expect_valid_curve(lw, curve, {a, b});
                const double best = std::min(reference[0].distance(a, b), reference[1].distance(a, b));
                const double traced = std::min(curve_cost(curve, fields[0]), curve_cost(curve, fields[1]));
                EXPECT_NEAR(traced, best, 1e-5 * best) << "k " << k << ", " << a << " -> " << b;
            }
        }
    }
}

// A needle triangle makes the arcs span more than the bucket ring's 2^14 widths, so the queue's
// buckets are wider than the cheapest arc and the search is label-correcting: a node may be
// lowered after it left the queue and be queued again, also into the bucket being emptied (the
// entries the queue's stale filter has already passed). Its traces are still the explicit
// graph's shortest paths.
TEST(LiveWire, LabelCorrectingSearchOnANeedleFindsShortestPaths) {
    MeshArrays m = grid(12, 12);
    const int needle = nearest_vertex(m.V, {0.5, 0.5, 0}), toward = nearest_vertex(m.V, {5.0 / 12, 0.5, 0});
    m.V.row(needle) = m.V.row(toward) + 1e-7 * (m.V.row(needle) - m.V.row(toward)) / (1.0 / 12);
    const SurfaceMesh mesh = SurfaceMesh::from_arrays(m.V, m.F);
    LiveWireOptions o;
    o.metric = LiveWireOptions::Metric::Isotropic;
    const LiveWire lw(m.V, m.F, o);
    const ReferenceGraph reference(mesh, o.steiner_points, MetricField{});
    for (const auto& [from, to] : std::vector<std::pair<Vec3, Vec3>>{
             {{0, 0.5, 0}, {1, 0.5, 0}}, {{0.5, 0, 0}, {0.5, 1, 0}}, {{0.1, 0.2, 0}, {0.9, 0.7, 0}}}) {
        const int a = nearest_vertex(m.V, from), b = nearest_vertex(m.V, to);
        const Curve curve = lw.trace({a, b});
        expect_valid_curve(lw, curve, {a, b});
        const double best = reference.distance(a, b);
        EXPECT_NEAR(curve_cost(curve, MetricField{}), best, 1e-5 * best) << a << " -> " << b;
    }
}
