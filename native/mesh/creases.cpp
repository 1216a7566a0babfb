#include "mesh/creases.h"

#include "measures/triangle_quality.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace lwr {

namespace {

//! Whether the normal of the face of halfedge h means something: the face is not a needle, or
//! a neighbour across one of its other edges is coplanar with it (a needle of a CAD part's flat
//! side, not a fold of a scan's noise).
bool reliable_normal(const SurfaceMesh& m, int h) {
    const int f = m.face(h);
    const auto c = m.face_vertices(f);
    if (triangle_min_angle(m.position(c[0]), m.position(c[1]), m.position(c[2])) >= kReliableNormalAngleDeg)
        return true;
    const double coplanar = std::cos(kCoplanarNeighbourDeg * M_PI / 180.0);
    for (int k : {m.next(h), m.prev(h)}) {
        const int g = m.face(SurfaceMesh::opposite(k));
        if (g >= 0 && m.face_normal(f).dot(m.face_normal(g)) > coplanar) return true;
    }
    return false;
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI; }

}  // namespace

bool is_sharp_edge(const SurfaceMesh& m, int e, double angle_deg) {
    const int f0 = m.face(2 * e), f1 = m.face(2 * e + 1);
    if (f0 < 0 || f1 < 0) return false;
    return m.face_normal(f0).dot(m.face_normal(f1)) < std::cos(angle_deg * M_PI / 180.0) && reliable_normal(m, 2 * e) &&
           reliable_normal(m, 2 * e + 1);
}

std::vector<int> corner_vertices(const SurfaceMesh& m) {
    const auto is_line = [&](int e) {
        return m.is_border_edge(e) || m.is_feature(e) || m.label(m.face(2 * e)) != m.label(m.face(2 * e + 1));
    };
    std::vector<int> corners;
    for (int v = 0; v < m.vertices_size(); ++v) {
        if (m.is_deleted_vertex(v) || m.is_isolated(v)) continue;
        int lines = 0, ends[2] = {-1, -1};
        m.for_each_outgoing(v, [&](int h) {
            if (!is_line(SurfaceMesh::edge(h))) return;
            if (lines < 2) ends[lines] = m.to_vertex(h);
            ++lines;
        });
        const Vec3& p = m.position(v);
        if (lines > 2 ||
            (lines == 2 && angle_between(p - m.position(ends[0]), m.position(ends[1]) - p) > kCornerTurnDeg))
            corners.push_back(v);
    }
    return corners;
}

std::vector<int> cone_vertices(const SurfaceMesh& m, double min_height) {
    std::vector<int> cones;
    for (int v = 0; v < m.vertices_size(); ++v) {
        if (m.is_deleted_vertex(v) || m.is_isolated(v) || m.is_border_vertex(v)) continue;
        double angles = 0;
        int ring = 0;
        Vec3 normal = Vec3::Zero(), mean = Vec3::Zero();
        const Vec3& p = m.position(v);
        m.for_each_outgoing(v, [&](int h) {
            const Vec3 a = m.position(m.to_vertex(h)) - p, b = m.position(m.to_vertex(m.next(h))) - p;
            angles += angle_between(a, b);
            normal += a.cross(b);
            mean += a;
            ++ring;
        });
        if (std::abs(360.0 - angles) > kConeDefectDeg && std::abs(normal.normalized().dot(mean / ring)) > min_height)
            cones.push_back(v);
    }
    return cones;
}

ScaleFeatures scale_features(const SurfaceMesh& m, double max_error, double min_angle_deg) {
    ScaleFeatures out;
    const double cut = kFeatureCutBounds * max_error;
    double total = 0;
    int edges = 0;
    for (int e = 0; e < m.edges_size(); ++e)
        if (!m.is_deleted_edge(e)) total += m.edge_length(e), ++edges;
    const double scale = edges > 0 ? total / edges : 0;
    std::vector<char> line(m.edges_size(), 0);
    for (int e = 0; e < m.edges_size(); ++e) {
        if (m.is_deleted_edge(e)) continue;
        if (m.is_border_edge(e)) {
            line[e] = 1;
            continue;
        }
        if (!is_sharp_edge(m, e, kMinCreaseDeg)) continue;
        const double theta = angle_between(m.face_normal(m.face(2 * e)), m.face_normal(m.face(2 * e + 1)));
        const double length = std::min(m.edge_length(e), scale);
        if (bend_cut(length, std::sin(0.5 * theta * M_PI / 180.0)) > cut) {
            line[e] = 1;
            out.creases.push_back(e);
        }
    }
    // A crease that makes a wedge sharper than min_angle_deg with the next line around a vertex
    // is left free: kept, it would pin triangles narrower than that (a pyramid's apex, a crease
    // meeting a border at a sharp angle); the error bound keeps it as well as it can.
    std::vector<int> sharp;
    for (int v = 0; v < m.vertices_size(); ++v) {
        if (m.is_deleted_vertex(v) || m.is_isolated(v)) continue;
        m.for_each_outgoing(v, [&](int h) {
            if (!line[SurfaceMesh::edge(h)] || m.is_border_halfedge(h)) return;
            double wedge = 0;
            for (int g = h;;) {
                const int b = m.prev(g);
                wedge += angle_between(m.position(m.to_vertex(g)) - m.position(v),
                                       m.position(m.from_vertex(b)) - m.position(v));
                g = SurfaceMesh::opposite(b);
                if (line[SurfaceMesh::edge(g)]) {
                    if (wedge < min_angle_deg) {
                        sharp.push_back(SurfaceMesh::edge(h));
                        sharp.push_back(SurfaceMesh::edge(g));
                    }
                    return;
                }
                if (m.is_border_halfedge(g) || g == h) return;
            }
        });
    }
    // Where such creases meet, the corner stays all the same (the pyramid's apex).
    std::vector<char> corner(m.vertices_size(), 0);
    for (int e : sharp)
        for (int i : {0, 1}) {
            const int v = m.to_vertex(2 * e + i);
            int lines = 0;
            m.for_each_outgoing(v, [&](int h) { lines += line[SurfaceMesh::edge(h)] != 0; });
            if (lines > 2) corner[v] = 1;
        }
    for (int e : sharp)
        if (!m.is_border_edge(e)) line[e] = 0;
    // A crease continues into another line at one end at least: a lone sharp edge is a scan's
    // tip or fold, no line of the shape.
    auto lines_at = [&](int v) {
        int n = 0;
        m.for_each_outgoing(v, [&](int h) { n += line[SurfaceMesh::edge(h)] != 0; });
        return n;
    };
    std::vector<int> lone;
    for (int e : out.creases)
        if (lines_at(m.to_vertex(2 * e)) == 1 && lines_at(m.to_vertex(2 * e + 1)) == 1) lone.push_back(e);
    for (int e : lone) line[e] = 0;
    out.creases.erase(std::remove_if(out.creases.begin(), out.creases.end(), [&](int e) { return !line[e]; }),
                      out.creases.end());
    for (int v = 0; v < m.vertices_size(); ++v) {
        if (m.is_deleted_vertex(v) || m.is_isolated(v)) continue;
        int lines = 0, ends[2] = {-1, -1};
        m.for_each_outgoing(v, [&](int h) {
            if (!line[SurfaceMesh::edge(h)]) return;
            if (lines < 2) ends[lines] = m.to_vertex(h);
            ++lines;
        });
        if (lines == 0) continue;
        bool keep = lines != 2;
        if (!keep) {
            const Vec3 &p = m.position(v), &a = m.position(ends[0]), &b = m.position(ends[1]);
            const double turn = angle_between(p - a, b - p);
            const double length = std::min({(p - a).norm(), (b - p).norm(), scale});
            keep = turn > kCornerTurnDeg || bend_cut(length, std::sin(0.5 * turn * M_PI / 180.0)) > cut;
        }
        corner[v] = corner[v] || keep;
    }
    for (int v = 0; v < m.vertices_size(); ++v)
        if (corner[v]) out.corners.push_back(v);
    return out;
}

}  // namespace lwr
