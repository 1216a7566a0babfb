#include "mesh/repair.h"

#include "measures/triangle_quality.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace lwr {

int split_nonmanifold_vertices(Points& V, Faces& F) {
    const long nv = V.rows(), nf = F.rows();
    for (long f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k)
            if (F(f, k) < 0 || F(f, k) >= nv)
                throw std::invalid_argument("split_nonmanifold_vertices: face " + std::to_string(f) +
                                            " has vertex index " + std::to_string(F(f, k)) + " out of range");
    // Corner 3f + k is vertex F(f, k) in face f; corners of one vertex joined through a shared
    // manifold edge belong to one fan (union-find).
    std::vector<long> parent(3 * nf);
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](long c) {
        while (parent[c] != c) c = parent[c] = parent[parent[c]];
        return c;
    };
    const auto corner_of = [&](long f, int v) {
        for (int k = 0; k < 3; ++k)
            if (F(f, k) == v) return 3 * f + k;
        return -1L;
    };
    std::vector<std::array<long, 3>> edges;  // (low vertex, high vertex, face)
    edges.reserve(3 * nf);
    for (long f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const long a = F(f, k), b = F(f, (k + 1) % 3);
            edges.push_back({std::min(a, b), std::max(a, b), f});
        }
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; i < edges.size();) {
        size_t j = i + 1;
        while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
        // Faces around an edge join one fan; around an edge of more than two faces too, so
        // that such an edge stays as it is, for the mesh check to name.
        for (size_t k = i + 1; k < j; ++k)
            for (int end : {0, 1}) {
                const int v = static_cast<int>(edges[i][end]);
                const long c0 = corner_of(edges[i][2], v), c1 = corner_of(edges[k][2], v);
                if (c0 >= 0 && c1 >= 0) parent[find(c0)] = find(c1);
            }
        i = j;
    }
    // The first fan met at a vertex keeps it; corners of any other fan move to a copy.
    std::vector<long> fan_of_vertex(nv, -1);
    std::vector<long> copy_of_fan(3 * nf, -1);
    std::vector<int> copied;  // source vertex of each copy
    for (long c = 0; c < 3 * nf; ++c) {
        const int v = F(c / 3, c % 3);
        const long fan = find(c);
        if (fan_of_vertex[v] < 0) fan_of_vertex[v] = fan;
        if (fan == fan_of_vertex[v]) continue;
        if (copy_of_fan[fan] < 0) {
            copy_of_fan[fan] = nv + static_cast<long>(copied.size());
            copied.push_back(v);
        }
        F(c / 3, c % 3) = static_cast<int>(copy_of_fan[fan]);
    }
    if (!copied.empty()) {
        V.conservativeResize(nv + static_cast<long>(copied.size()), 3);
        for (size_t i = 0; i < copied.size(); ++i) V.row(nv + static_cast<long>(i)) = V.row(copied[i]);
    }
    return static_cast<int>(copied.size());
}

namespace {

// A face's shortest edge at most this fraction of its longest: its ends (nearly) coincide.
constexpr double kCoincidentRatio = 1e-3;
// Repairs may make a neighbour degenerate in turn; rounds until none is left or nothing changes.
constexpr int kDegenerateRounds = 16;
// A face whose angle opposite an edge is below this (degrees) is a needle on that edge.
constexpr double kWeldNeedleDeg = 5;
// The turn of a face's normal (degrees) beyond which a repair's collapse folds it over.
constexpr double kFoldTurnDeg = 60;

bool is_degenerate_face(const SurfaceMesh& m, int f) {
    const auto t = m.face_vertices(f);
    return is_degenerate_triangle(m.position(t[0]), m.position(t[1]), m.position(t[2]));
}

// Collapses the edge of h in the direction that keeps a locked vertex and folds nothing (with
// \p any_turn, only makes no face degenerate: inside a crumpled fold every collapse turns a
// face's normal, and a turned face is still better than one without area).
bool collapse_edge(SurfaceMesh& m, int h, bool any_turn = false) {
    for (int c : {h, SurfaceMesh::opposite(h)}) {
        if (m.is_locked(m.from_vertex(c)) || !m.is_collapse_ok(c) ||
            m.collapse_folds_over(c, any_turn ? 180.0 : kFoldTurnDeg))
            continue;
        m.collapse(c);
        return true;
    }
    return false;
}

bool flip_cap(SurfaceMesh& m, int h) {
    const int e = SurfaceMesh::edge(h);
    if (m.is_feature(e) || !m.is_flip_ok(e) || m.label(m.face(h)) != m.label(m.face(SurfaceMesh::opposite(h))))
        return false;
    m.flip(e);
    return true;
}

bool remove_degenerate_face(SurfaceMesh& m, int f, bool any_turn) {
    std::array<int, 3> by_length = {m.halfedge_of_face(f), 0, 0};
    by_length[1] = m.next(by_length[0]);
    by_length[2] = m.next(by_length[1]);
    std::sort(by_length.begin(), by_length.end(),
              [&](int a, int b) { return m.edge_length(SurfaceMesh::edge(a)) < m.edge_length(SurfaceMesh::edge(b)); });
    const double s = m.edge_length(SurfaceMesh::edge(by_length[0]));
    const double l = m.edge_length(SurfaceMesh::edge(by_length[2]));
    if (s <= kCoincidentRatio * l && collapse_edge(m, by_length[0])) return true;
    // The faces the other repairs left (their flips and collapses undo each other in a fold):
    // the shortest edge that may collapse does, whatever it turns.
    if (any_turn)
        for (int h : by_length)
            if (collapse_edge(m, h, true)) return true;
    // A cap whose flip would duplicate an edge sits in a fold of slivers (a valence-3 vertex on
    // top of it): a collapse along one of its short edges, which add up to the long one, removes it.
    if (flip_cap(m, by_length[2]) || collapse_edge(m, by_length[0]) || collapse_edge(m, by_length[1])) return true;
    // A corner of valence 3 off the border is the tip of a fin of slivers: its three faces become
    // one (which the next round may find degenerate too, and collapse: two corners that coincide
    // may share the tip as a third neighbour, which forbids their collapse while it stays).
    for (int h : by_length) {
        const int v = m.from_vertex(h);
        if (m.valence(v) != 3 || m.is_border_vertex(v) || m.is_locked(v)) continue;
        std::vector<int> out;
        m.for_each_outgoing(v, [&](int g) { out.push_back(g); });
        for (int g : out)
            if (m.is_collapse_ok(g)) {
                m.collapse(g);
                return true;
            }
    }
    // Two corners that coincide but may not collapse (they share more neighbours than the two
    // faces of their edge): the needle's other long edge flips, which leaves the surface as it
    // is (its ends are one point) and takes one shared neighbour away for the next round.
    return s <= kCoincidentRatio * l && flip_cap(m, by_length[1]);
}

}  // namespace

std::vector<int> degenerate_faces(const Points& V, const Faces& F) {
    std::vector<int> out;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        if (is_degenerate_triangle(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)))) out.push_back(static_cast<int>(f));
    return out;
}

DegenerateReport remove_degenerate_faces(SurfaceMesh& m) {
    DegenerateReport report;
    for (bool any_turn : {false, true})
        for (int round = 0; round < kDegenerateRounds; ++round) {
            bool changed = false;
            for (int f = 0; f < m.faces_size(); ++f)
                if (!m.is_deleted_face(f) && is_degenerate_face(m, f) && remove_degenerate_face(m, f, any_turn)) {
                    ++report.removed;
                    changed = true;
                }
            if (!changed) break;
        }
    for (int f = 0; f < m.faces_size(); ++f) report.left += !m.is_deleted_face(f) && is_degenerate_face(m, f);
    if (m.has_garbage()) m.garbage_collection();
    return report;
}

int weld_short_edges(SurfaceMesh& m, double distance, const std::vector<int>& corners, const std::vector<int>& sharp) {
    std::vector<char> corner(m.vertices_size(), 0), on_line(m.vertices_size(), 0);
    for (int v : corners) corner[v] = on_line[v] = 1;
    for (int v : sharp) on_line[v] = 1;
    // Only the short side of a needle from a corner to a line: elsewhere an edge shorter than the
    // bound is the surface's own detail (across a thin part, a fine scan), which the remesh keeps
    // or drops itself.
    auto short_side_of_needle = [&](int e) {
        const int a = m.to_vertex(2 * e), b = m.to_vertex(2 * e + 1);
        if (!(corner[a] && on_line[b]) && !(corner[b] && on_line[a])) return false;
        for (int h : {2 * e, 2 * e + 1}) {
            if (m.is_border_halfedge(h)) continue;
            const Vec3& apex = m.position(m.to_vertex(m.next(h)));
            if (triangle_angles(apex, m.position(m.from_vertex(h)), m.position(m.to_vertex(h)))[0] < kWeldNeedleDeg)
                return true;
        }
        return false;
    };
    auto on_label_boundary = [&](int v) {
        bool on = false;
        m.for_each_outgoing(v, [&](int h) { on |= is_label_boundary(m, SurfaceMesh::edge(h)); });
        return on;
    };
    int welded = 0;
    for (bool changed = true; changed;) {
        changed = false;
        std::vector<std::pair<double, int>> short_edges;
        for (int e = 0; e < m.edges_size(); ++e)
            if (!m.is_deleted_edge(e) && m.edge_length(e) < distance && short_side_of_needle(e))
                short_edges.push_back({m.edge_length(e), e});
        std::sort(short_edges.begin(), short_edges.end());
        for (const auto& [length, e] : short_edges) {
            if (m.is_deleted_edge(e) || !short_side_of_needle(e)) continue;
            for (int h : {2 * e, 2 * e + 1}) {
                const int v = m.from_vertex(h);
                if (m.is_locked(v) || m.is_border_vertex(v) || on_label_boundary(v) || !m.is_collapse_ok(h) ||
                    m.collapse_folds_over(h))
                    continue;
                m.collapse(h);
                ++welded;
                changed = true;
                break;
            }
        }
    }
    if (m.has_garbage()) m.garbage_collection();
    return welded;
}

}  // namespace lwr
