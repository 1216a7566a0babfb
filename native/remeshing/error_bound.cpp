#include "remeshing/error_bound.h"

#include "measures/triangle_quality.h"
#include "mesh/creases.h"
#include "mesh/parallel.h"
#include "remeshing/sizing.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <tuple>

namespace lwr {

namespace {

// Points projected between two progress reports (the bound's set-up, the pull towards the reference).
constexpr int kSetupBlock = 1 << 12;

Vec3 corner(const Points& V, const Faces& F, Eigen::Index f, int k) { return V.row(F(f, k)).transpose(); }

//! A triangle's corners and box, for the tests of many points against it.
struct Corners {
    Vec3 a, b, c, lo, hi;
    double extent;  //!< the box's largest coordinate magnitude
    Corners(const Vec3& a_, const Vec3& b_, const Vec3& c_)
        : a(a_),
          b(b_),
          c(c_),
          lo(a.cwiseMin(b).cwiseMin(c)),
          hi(a.cwiseMax(b).cwiseMax(c)),
          extent(lo.cwiseAbs().cwiseMax(hi.cwiseAbs()).maxCoeff()) {}
};

//! Whether triangle \p t lies surely farther than sqrt(\p sq) from q: the box around it does
//! (the box is never farther than the triangle). The margin covers the rounding of
//! closest_point_on_triangle(), so a triangle this skips would not have been the nearer or within.
bool surely_beyond(const Vec3& q, const Corners& t, double sq) {
    const double box_sq = (t.lo - q).cwiseMax(q - t.hi).cwiseMax(0.0).squaredNorm();
    const double margin = 1e-9 * std::max(q.cwiseAbs().maxCoeff(), t.extent);
    const double reach = std::sqrt(sq) + margin;
    return box_sq > reach * reach;
}
bool surely_beyond(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, double sq) {
    return surely_beyond(q, Corners(a, b, c), sq);
}

double sq_distance(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
    Vec3 bary;
    return (closest_point_on_triangle(q, a, b, c, bary) - q).squaredNorm();
}

//! Whether triangle (a, b, c) lies within sqrt(\p sq) of q (its box first).
bool triangle_within(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, double sq) {
    return !surely_beyond(q, a, b, c, sq) && sq_distance(q, a, b, c) <= sq;
}

//! Whether a face of \p faces of \p mesh lies within sqrt(\p sq) of q.
bool any_face_within(const SurfaceMesh& mesh, const Vec3& q, const std::vector<int>& faces, double sq) {
    for (int f : faces) {
        const auto t = mesh.face_vertices(f);
        if (triangle_within(q, mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]), sq)) return true;
    }
    return false;
}

//! The face of \p faces (with their \p corners) nearest to q and the squared distance (-1, inf
//! for none); \p hint: a face likely nearest, tried first (the answer does not depend on it).
std::pair<int, double> nearest_face(const Vec3& q, const std::vector<int>& faces, const std::vector<Corners>& corners,
                                    int hint) {
    std::pair<int, double> best = {kInvalid, std::numeric_limits<double>::infinity()};
    // The hint first (the face q rode on: nearest as a rule), so that the faces surely farther
    // need no closest point; of equally near faces the first in `faces` wins, as without it.
    const auto first = std::find(faces.begin(), faces.end(), hint);
    size_t at = faces.size();  // best's index
    if (first != faces.end()) {
        const Corners& t = corners[static_cast<size_t>(first - faces.begin())];
        const double d = sq_distance(q, t.a, t.b, t.c);
        if (d < best.second) at = static_cast<size_t>(first - faces.begin()), best = {hint, d};
    }
    for (size_t i = 0; i < faces.size(); ++i) {
        if (i == at) continue;
        const Corners& t = corners[i];
        if (surely_beyond(q, t, best.second)) continue;
        const double d = sq_distance(q, t.a, t.b, t.c);
        if (d < best.second || (d == best.second && i < at)) best = {faces[i], d}, at = i;
    }
    return best;
}

std::vector<Corners> corners_of(const SurfaceMesh& mesh, const std::vector<int>& faces) {
    std::vector<Corners> out;
    out.reserve(faces.size());
    for (int f : faces) {
        const auto t = mesh.face_vertices(f);
        out.emplace_back(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]));
    }
    return out;
}

}  // namespace

Points reference_samples(const Points& V, const Faces& F, double max_error) {
    if (!(max_error > 0) || !std::isfinite(max_error)) return V;  // no bound, or none to sample at
    std::vector<ReferenceEdge> bent;                              // the bends a chord cuts beyond the bound
    double total = 0;                                             // their length
    for (const ReferenceEdge& e : reference_edges(V, F))
        if (e.cut > max_error) bent.push_back(e), total += e.length;
    // The count scales with the mesh, not with the bound: a bound far below the faces' size
    // (every edge a coarse bend) spaces the points wider rather than making millions.
    const double budget = std::max<double>(kReferenceSampleBudget, static_cast<double>(V.rows()));
    const double spacing = std::max(kReferenceSpacingBounds * max_error, total / budget);
    std::vector<Vec3> extra;
    for (const ReferenceEdge& e : bent) {
        const Vec3 pa = V.row(e.a).transpose(), pb = V.row(e.b).transpose();
        const int k = static_cast<int>(std::ceil(e.length / spacing));
        for (int j = 1; j < k; ++j) extra.push_back(pa + static_cast<double>(j) / k * (pb - pa));
        // And the midpoint, where a remesh that rounds the bend between two points cuts it deepest.
        if (k % 2) extra.push_back(0.5 * (pa + pb));
    }
    Points out(V.rows() + static_cast<Eigen::Index>(extra.size()), 3);
    out.topRows(V.rows()) = V;
    for (size_t i = 0; i < extra.size(); ++i) out.row(V.rows() + static_cast<Eigen::Index>(i)) = extra[i].transpose();
    return out;
}

Points missed_face_points(const SurfaceMesh& mesh, const Points& V, const Faces& F, double max_error) {
    if (!(max_error > 0) || !std::isfinite(max_error) || mesh.n_faces() == 0) return Points(0, 3);
    // The grid's spacing: the samples' own, or wider where the reference is too large for the
    // budget (about a point per spacing^2 / 2 of area).
    double area = 0;
    std::vector<double> longest(F.rows());
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Vec3 c[3] = {corner(V, F, f, 0), corner(V, F, f, 1), corner(V, F, f, 2)};
        area += 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
        longest[f] = std::max({(c[1] - c[0]).norm(), (c[2] - c[1]).norm(), (c[0] - c[2]).norm()});
    }
    double spacing = std::max(kReferenceSpacingBounds * max_error, std::sqrt(2 * area / kFaceSampleBudget));
    // Per face the points inside it with weights i / n, j / n, k / n of its corners (n: its
    // longest edge over the spacing): (n - 1)(n - 2) / 2 of them. Long slivers have more than
    // their area says, so the spacing widens until the count is within the budget.
    auto divisions = [&](Eigen::Index f) { return std::ceil(longest[f] / spacing); };
    for (;;) {
        double count = 0;
        for (Eigen::Index f = 0; f < F.rows(); ++f)
            count += 0.5 * std::max(0.0, (divisions(f) - 1) * (divisions(f) - 2));
        if (count <= kFaceSampleBudget) break;
        spacing *= std::max(1.01, std::sqrt(count / kFaceSampleBudget));
    }
    std::vector<Vec3> points;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Vec3 c[3] = {corner(V, F, f, 0), corner(V, F, f, 1), corner(V, F, f, 2)};
        const int n = static_cast<int>(divisions(f));
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                const int k = n - i - j;
                if (i == 0 || j == 0 || k == 0) continue;  // a corner or on an edge
                points.push_back((i * c[0] + j * c[1] + k * c[2]) / n);
            }
    }
    const AabbTree tree(mesh.points(), mesh.faces());
    std::vector<char> missed(points.size(), 0);
    const double limit_sq = max_error * max_error;
    parallel_for(static_cast<int>(points.size()), [&](int i) { missed[i] = !tree.within(points[i], limit_sq); });
    Points out(std::count(missed.begin(), missed.end(), 1), 3);
    Eigen::Index r = 0;
    for (size_t i = 0; i < points.size(); ++i)
        if (missed[i]) out.row(r++) = points[i].transpose();
    return out;
}

namespace {

//! A point of the reference the mesh misses, and where the mesh should reach for it: edge
//! (split there) or face (its edge nearest to q).
struct Miss {
    double sq;
    Vec3 q;
    int edge = kInvalid, face = kInvalid;
    Vec3 from;  //!< the mesh's point nearest to q (the edge's midpoint, the face's centroid)
};

//! The misses of the mesh's edge midpoints and face centroids: those of \p back (the edges'
//! nearest points of the reference, then the faces') farther than sqrt(\p limit_sq).
void append_misses(const SurfaceMesh& mesh, const std::vector<ClosestPoint>& back, double limit_sq,
                   std::vector<Miss>& misses) {
    const int ne = mesh.edges_size();
    for (int i = 0; i < static_cast<int>(back.size()); ++i) {
        if (!(back[i].sq_distance > limit_sq)) continue;
        Vec3 from;
        if (i < ne) {
            from = 0.5 * (mesh.position(mesh.to_vertex(2 * i)) + mesh.position(mesh.to_vertex(2 * i + 1)));
        } else {
            const auto t = mesh.face_vertices(i - ne);
            from = (mesh.position(t[0]) + mesh.position(t[1]) + mesh.position(t[2])) / 3;
        }
        misses.push_back({back[i].sq_distance, back[i].point, i < ne ? i : kInvalid, i < ne ? kInvalid : i - ne, from});
    }
}

//! The edge of face \p f nearest to \p q that is not constrained (kInvalid for none), and the
//! parameter of the point of it nearest to q (from its halfedge's start).
std::pair<int, double> nearest_free_edge(const SurfaceMesh& mesh, int f, const Vec3& q) {
    std::pair<int, double> best = {kInvalid, 0.5};
    double best_sq = std::numeric_limits<double>::infinity();
    const int h0 = mesh.halfedge_of_face(f);
    for (int h : {h0, mesh.next(h0), mesh.prev(h0)}) {
        if (mesh.is_feature(SurfaceMesh::edge(h))) continue;
        const Vec3 &a = mesh.position(mesh.from_vertex(h)), &b = mesh.position(mesh.to_vertex(h));
        const double len_sq = (b - a).squaredNorm();
        if (!(len_sq > 0)) continue;
        const double t = std::clamp((q - a).dot(b - a) / len_sq, 0.0, 1.0);
        const double d = (a + t * (b - a) - q).squaredNorm();
        if (d < best_sq) best_sq = d, best = {h, t};
    }
    return best;
}

//! The largest squared distance from \p faces' centroids and edge midpoints (and, with
//! \p vertices, their corners) to the reference.
double farthest_sq(const SurfaceMesh& mesh, const AabbTree& reference, const std::vector<int>& faces, double limit_sq,
                   bool vertices) {
    double far = 0;  // found only beyond limit_sq: the bound check sorts the rest out
    for (int g : faces) {
        const auto c = mesh.face_vertices(g);
        const Vec3 &x = mesh.position(c[0]), &y = mesh.position(c[1]), &z = mesh.position(c[2]);
        const Vec3 samples[] = {(x + y + z) / 3, 0.5 * (x + y), 0.5 * (y + z), 0.5 * (z + x), x, y, z};
        for (int k = 0; k < (vertices ? 7 : 4); ++k)
            if (!reference.within(samples[k], std::max(far, limit_sq)))
                far = reference.closest_point(samples[k]).sq_distance;
    }
    return far;
}

//! Meets a slight miss by shifting the vertices of the edge or face nearest to it all by the same
//! vector towards the reference point (at most kRepairShiftBounds bounds, to kRepairReachBounds
//! of it): no vertex is added and the faces keep their shapes, where a split would leave a vertex
//! of four faces next to two of seven, which phase 2 cannot always even out within the bound.
//! Not for a vertex that is locked or on a constrained edge or the border (those slide, if at
//! all, along their lines), nor where a face turns or any of the faces' points then lies farther
//! from the reference than the bound and than it did. Returns whether it shifted; \p changed
//! then marks the faces around the vertices.
bool shift_towards(SurfaceMesh& mesh, const AabbTree& reference, const Miss& m, double max_error,
                   std::vector<char>& changed) {
    const double d = std::sqrt(m.sq), shift = d - kRepairReachBounds * max_error;
    if (!(shift > 0) || shift > kRepairShiftBounds * max_error) return false;
    std::array<int, 3> ends{};
    int count = 0;
    if (m.edge != kInvalid) {
        ends[count++] = mesh.to_vertex(2 * m.edge);
        ends[count++] = mesh.to_vertex(2 * m.edge + 1);
    } else {
        for (int v : mesh.face_vertices(m.face)) ends[count++] = v;
    }
    std::vector<int> faces;
    for (int k = 0; k < count; ++k) {
        const int v = ends[k];
        bool free = !mesh.is_locked(v);
        mesh.for_each_outgoing(v, [&](int h) {
            const int e = SurfaceMesh::edge(h);
            free = free && !mesh.is_feature(e) && !mesh.is_border_edge(e);
        });
        if (!free) return false;
        mesh.for_each_face_of_vertex(v, [&](int g) {
            if (std::find(faces.begin(), faces.end(), g) == faces.end()) faces.push_back(g);
        });
    }
    for (int g : faces)
        if (changed[g]) return false;
    const double limit_sq = max_error * max_error;
    std::vector<Vec3> normals;
    for (int g : faces) normals.push_back(mesh.face_normal(g));
    const double before = farthest_sq(mesh, reference, faces, limit_sq, true);
    const Vec3 step = shift / d * (m.q - m.from);
    for (int k = 0; k < count; ++k) mesh.set_position(ends[k], mesh.position(ends[k]) + step);
    bool keep = farthest_sq(mesh, reference, faces, limit_sq, true) <= std::max(before, limit_sq);
    // The step is a fraction of the bound, far below the faces' size: a face that turns more
    // than a few degrees is one of a thin fold.
    for (size_t k = 0; k < faces.size() && keep; ++k) keep = mesh.face_normal(faces[k]).dot(normals[k]) > 0.99;
    if (!keep) {
        for (int k = 0; k < count; ++k) mesh.set_position(ends[k], mesh.position(ends[k]) - step);
        return false;
    }
    for (int g : faces) changed[g] = 1;
    return true;
}

}  // namespace

int insert_missed_points(SurfaceMesh& mesh, const AabbTree& reference, const Points& reference_points,
                         double max_error) {
    if (!(max_error > 0) || !std::isfinite(max_error)) return 0;
    const double limit_sq = max_error * max_error;
    int inserted = 0;
    // After the first round only what the last one touched is measured again: the points it
    // missed, and the faces it changed with their edges (a split moves the mesh only there).
    std::vector<int> points(reference_points.rows());
    std::iota(points.begin(), points.end(), 0);
    std::vector<char> changed;  // empty: every face
    // Points between 1 - kRepairShiftBounds bounds and the bound of the mesh before the first
    // round: a shift of the face nearest one (at most kRepairShiftBounds, once) may take it beyond.
    std::vector<std::pair<int, int>> near_limit;  // and the face nearest to each
    const double safe_sq = std::pow(std::max(0.0, 1 - kRepairShiftBounds) * max_error, 2);
    for (int round = 0; round < kBoundRepairRounds; ++round) {
        std::vector<Miss> misses;
        // Backward: points of the reference beyond the bound of the mesh, reached from the face nearest them.
        // Nearly all points are within it: the bound check, which stops at the first face within,
        // sorts them out before the search for the nearest.
        std::vector<ClosestPoint> found(points.size());  // sq_distance 0: within
        const int faces = mesh.faces_size();
        if (!points.empty() && static_cast<double>(points.size()) < std::log2(faces)) {
            // A tree costs about log2(faces) triangle tests per face to build: for fewer points
            // than that, each visits every face.
            parallel_for(static_cast<int>(points.size()), [&](int i) {
                const Vec3 q = reference_points.row(points[i]).transpose();
                ClosestPoint& best = found[i];
                best.sq_distance = std::numeric_limits<double>::infinity();
                for (int f = 0; f < faces; ++f) {
                    const auto t = mesh.face_vertices(f);
                    Vec3 bary;
                    const Vec3 p = closest_point_on_triangle(q, mesh.position(t[0]), mesh.position(t[1]),
                                                             mesh.position(t[2]), bary);
                    const double d = (p - q).squaredNorm();
                    if (d < best.sq_distance) best.sq_distance = d, best.point = p, best.face = f;
                }
            });
        } else if (!points.empty()) {
            const AabbTree tree(mesh.points(), mesh.faces());  // its rows are the faces: no garbage
            parallel_for(static_cast<int>(points.size()), [&](int i) {
                const Vec3 q = reference_points.row(points[i]).transpose();
                // The first round needs the distance of those beyond safe_sq too (near_limit).
                if (round == 0)
                    found[i] = tree.closest_point(q, limit_sq);
                else if (!tree.within(q, limit_sq))
                    found[i] = tree.closest_point(q);
            });
        }
        std::vector<int> missed;
        for (size_t i = 0; i < points.size(); ++i)
            if (found[i].sq_distance > limit_sq) {
                missed.push_back(points[i]);
                misses.push_back({found[i].sq_distance, reference_points.row(points[i]).transpose(), kInvalid,
                                  found[i].face, found[i].point});
            } else if (round == 0 && found[i].sq_distance > safe_sq) {
                near_limit.emplace_back(points[i], found[i].face);
            }
        points = std::move(missed);
        // Forward: the mesh's edge midpoints and face centroids beyond the bound of the reference,
        // moved onto their projections (those may lie nearer another part of the mesh: a thin part).
        const int ne = mesh.edges_size(), nf = mesh.faces_size();
        auto measured = [&](int f) { return changed.empty() || (f != kInvalid && changed[f]); };
        std::vector<ClosestPoint> back(ne + nf);  // edges, then faces
        // Face by face, each edge with the face of its first halfedge (else its other): a face's
        // centroid and its edges' midpoints lie on the same few reference triangles, which the
        // tree tries first (its last answer).
        parallel_for(nf, [&](int f) {
            const int h0 = mesh.halfedge_of_face(f);
            const auto t = mesh.face_vertices(f);
            const Vec3 centroid = (mesh.position(t[0]) + mesh.position(t[1]) + mesh.position(t[2])) / 3;
            if (measured(f) && !reference.within(centroid, limit_sq)) back[ne + f] = reference.closest_point(centroid);
            for (int h : {h0, mesh.next(h0), mesh.prev(h0)}) {
                const int e = SurfaceMesh::edge(h), f0 = mesh.face(2 * e), f1 = mesh.face(2 * e + 1);
                if ((f0 != kInvalid ? f0 : f1) != f || (!measured(f0) && !measured(f1))) continue;
                const Vec3 p = 0.5 * (mesh.position(mesh.to_vertex(2 * e)) + mesh.position(mesh.to_vertex(2 * e + 1)));
                if (!reference.within(p, limit_sq)) back[e] = reference.closest_point(p);
            }
        });
        append_misses(mesh, back, limit_sq, misses);
        if (misses.empty()) break;
        // Farthest first; faces changed in this round wait for the next (the tree has the old ones).
        std::sort(misses.begin(), misses.end(), [](const Miss& x, const Miss& y) { return x.sq > y.sq; });
        changed.assign(nf, 0);
        int done = 0, shifted = 0;
        for (const Miss& m : misses) {
            // First round only: each vertex shifts at most once, so near_limit holds every point
            // a shift may have taken beyond the bound.
            if (round == 0 && shift_towards(mesh, reference, m, max_error, changed)) {
                ++shifted;
                continue;
            }
            int h = kInvalid;
            double t = 0.5;
            if (m.edge != kInvalid) {
                if (!mesh.is_feature(m.edge)) h = SurfaceMesh::halfedge_of_edge(m.edge, 0);
            } else if (!changed[m.face]) {
                std::tie(h, t) = nearest_free_edge(mesh, m.face, m.q);
            }
            if (h == kInvalid) continue;
            const int f0 = mesh.face(h), f1 = mesh.face(SurfaceMesh::opposite(h));
            if ((f0 != kInvalid && changed[f0]) || (f1 != kInvalid && changed[f1])) continue;
            for (int g : {f0, f1})
                if (g != kInvalid) changed[g] = 1;
            // Away from the edge's ends, so that no new edge is shorter than a fifth of it.
            t = std::clamp(t, 0.2, 0.8);
            const Vec3 a = mesh.position(mesh.from_vertex(h)), b = mesh.position(mesh.to_vertex(h));
            const int v = mesh.split(SurfaceMesh::edge(h), a + t * (b - a));
            changed.resize(mesh.faces_size(), 1);
            ++inserted, ++done;
            // Onto q unless a face around v turns over, or its faces then leave the reference
            // farther than the bound and than they were (q on another sheet of a thin part):
            // then it stays on the edge.
            std::vector<int> ring;
            std::vector<Vec3> normals;
            mesh.for_each_face_of_vertex(v, [&](int g) {
                ring.push_back(g);
                normals.push_back(mesh.face_normal(g));
            });
            const double before = farthest_sq(mesh, reference, ring, limit_sq, false);
            const Vec3 p = mesh.position(v);
            mesh.set_position(v, m.q);
            bool keep = farthest_sq(mesh, reference, ring, limit_sq, false) <= std::max(before, limit_sq);
            for (size_t k = 0; k < ring.size(); ++k) keep = keep && mesh.face_normal(ring[k]).dot(normals[k]) > 0;
            if (!keep) mesh.set_position(v, p);
        }
        // A point whose nearest face is as it was stays as near as it was.
        if (shifted > 0)
            for (const auto& [p, f] : near_limit)
                if (changed[f]) points.push_back(p);
        if (done == 0 && shifted == 0) break;
    }
    return inserted;
}

ErrorBound::ErrorBound(SurfaceMesh& mesh, const AabbTree& reference, double max_error, const Points& reference_points,
                       const Progress& progress)
    : m_(mesh),
      ref_(reference),
      max_error_sq_(max_error * max_error),
      samples_(mesh.add_property<FaceProperty<std::vector<Sample>>>("error_bound:samples")) {
    // Points of the reference that must stay within max_error of the mesh (or no farther than
    // they start): the start mesh's vertices and face centroids projected onto it, and the
    // caller's points of it (between the start mesh's samples of a coarse face the reference
    // may bend). Each rides on the face nearest to it, so that an operation needs to check
    // only those of the faces it replaces.
    const int nf = m_.faces_size(), nv = m_.vertices_size();
    const int n = nf + nv + static_cast<int>(reference_points.rows());
    const AabbTree start(m_.points(), m_.faces());
    std::vector<Sample> all(n);
    std::vector<int> face(n, kInvalid);
    auto centroid = [&](int f) {
        const auto t = m_.face_vertices(f);
        return Vec3((m_.position(t[0]) + m_.position(t[1]) + m_.position(t[2])) / 3);
    };
    // A start sample lies next to its own face (a centroid) or ring (a vertex): the distance to
    // those bounds the search from the start. Any bound at least the nearest distance gives the
    // unbounded search's answer (AabbTree::closest_point); the tree's rows are m_'s faces only
    // when nothing is deleted.
    const bool compact = m_.n_faces() == nf && m_.n_vertices() == nv;
    auto sq_distance_to = [&](const Vec3& q, int f) {
        const auto t = m_.face_vertices(f);
        Vec3 bary;
        return (closest_point_on_triangle(q, m_.position(t[0]), m_.position(t[1]), m_.position(t[2]), bary) - q)
            .squaredNorm();
    };
    // In blocks, between which progress is reported: a remesh of 100k faces takes seconds here.
    for (int first = 0; first < n; first += kSetupBlock) {
        try {
            report_progress(progress, 0);
        } catch (...) {
            m_.remove_property(samples_);  // no destructor runs for a constructor that throws
            throw;
        }
        parallel_for(std::min(kSetupBlock, n - first), [&](int k) {
            const int i = first + k;
            if (i >= nf && i < nf + nv && m_.is_isolated(i - nf)) return;
            // The start mesh lies near the reference (within the bound, but where phase 1
            // missed it): the bound is the projection's hint.
            const Vec3 q = i < nf        ? project(centroid(i), max_error_sq_)
                           : i < nf + nv ? project(m_.position(i - nf), max_error_sq_)
                                         : Vec3(reference_points.row(i - nf - nv).transpose());
            double hint = -1;  // none
            if (compact && i < nf)
                hint = sq_distance_to(q, i);
            else if (compact && i < nf + nv) {
                hint = std::numeric_limits<double>::infinity();
                m_.for_each_face_of_vertex(i - nf, [&](int f) { hint = std::min(hint, sq_distance_to(q, f)); });
            }
            // The margin covers the rounding of the tree's own distance to the same face.
            const ClosestPoint cp =
                hint >= 0 && std::isfinite(hint) ? start.closest_point(q, hint * (1 + 1e-9)) : start.closest_point(q);
            all[i] = {q, cp.sq_distance};
            face[i] = cp.face;
        });
    }
    for (int i = 0; i < n; ++i)
        if (face[i] != kInvalid) samples_[face[i]].push_back(all[i]);
}

bool ErrorBound::within_error(const std::vector<Tri>& tris, const std::vector<Vec3>& moved, FaceList old_faces,
                              bool sample_new) const {
    // Where the start mesh is already farther than the bound (phase 1 may leave it so), a move
    // may go no farther than the patch it replaces: else every move there is refused, and its
    // slivers stay.
    double patch_sq = -1;  // computed when first needed
    auto near = [&](const Vec3& q) {
        if (near_reference(q)) return true;
        if (!patch_allowance_) return false;
        if (patch_sq < 0) patch_sq = patch_distance_sq(old_faces);
        return patch_sq > limit_sq_ && ref_.within(q, patch_sq);
    };
    for (const Vec3& p : moved)
        if (!near(p)) return false;
    for (const Tri& t : tris) {
        if (!sample_new) break;
        if (!near((t.a + t.b + t.c) / 3) || !near(0.5 * (t.a + t.b))) return false;
        if (!t.in_closed_ring && (!near(0.5 * (t.b + t.c)) || !near(0.5 * (t.c + t.a)))) return false;
    }
    std::vector<int> around;  // filled when first needed
    const int n = static_cast<int>(tris.size());
    // A relocation's triangles are its faces in order, and a sample is nearest to (within the
    // bound of) its own face's triangle as a rule: that one is tried first.
    const bool parallel = n == static_cast<int>(old_faces.end() - old_faces.begin());
    int j = 0;  // the face's index in old_faces
    for (const int* it = old_faces.begin(); it != old_faces.end(); ++it, ++j)
        for (const Sample& s : samples_[*it]) {
            double allowed = std::max(limit_sq_, s.start_sq);
            if (s.start_sq > limit_sq_ && s.start_sq < max_error_sq_)
                allowed = std::min(max_error_sq_, drift_sq_ * s.start_sq);
            bool covered = false;
            for (int k = 0; k < n && !covered; ++k) {
                const Tri& t = tris[parallel ? (j + k) % n : k];
                covered = triangle_within(s.q, t.a, t.b, t.c, allowed);
            }
            if (covered) continue;
            // A sample near the patch's rim may be covered by a face just outside it.
            if (around.empty()) around = surrounding(old_faces);
            if (!any_within(s.q, around, allowed)) return false;
        }
    return true;
}

double ErrorBound::patch_distance_sq(FaceList faces) const {
    // A relocation tries many positions against one patch: its distance is found once.
    if (patch_generation_ == generation_ &&
        std::equal(faces.begin(), faces.end(), patch_faces_.begin(), patch_faces_.end()))
        return patch_sq_;
    double d = 0;
    for (int f : faces) {
        const auto t = m_.face_vertices(f);
        const Vec3 &a = m_.position(t[0]), &b = m_.position(t[1]), &c = m_.position(t[2]);
        for (const Vec3& q : {Vec3((a + b + c) / 3), Vec3(0.5 * (a + b)), Vec3(0.5 * (b + c)), Vec3(0.5 * (c + a))})
            d = std::max(d, ref_.closest_point(q).sq_distance);
    }
    patch_faces_.assign(faces.begin(), faces.end());
    patch_generation_ = generation_;
    return patch_sq_ = d;
}

std::vector<int> ErrorBound::surrounding(FaceList old_faces) const {
    // Sorted for the membership test: a patch around a vertex of valence k has k faces, each
    // with vertices of valence k, and a linear search made a collapse there cubic in k.
    std::vector<int> old(old_faces.begin(), old_faces.end());
    std::sort(old.begin(), old.end());
    std::vector<int> out;
    for (int f : old)
        for (int v : m_.face_vertices(f))
            m_.for_each_face_of_vertex(v, [&](int g) {
                if (!std::binary_search(old.begin(), old.end(), g)) out.push_back(g);
            });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

bool ErrorBound::any_within(const Vec3& q, const std::vector<int>& faces, double sq) const {
    return any_face_within(m_, q, faces, sq);
}

ErrorBound::Taken ErrorBound::take_samples(FaceList old_faces, bool moving_within) {
    ++generation_;  // every change of the mesh starts here
    Taken taken{{}, moving_within ? std::vector<int>() : surrounding(old_faces), {}};
    for (int f : old_faces) {
        taken.samples.insert(taken.samples.end(), samples_[f].begin(), samples_[f].end());
        taken.from.insert(taken.from.end(), samples_[f].size(), f);
        samples_[f].clear();
    }
    return taken;
}

void ErrorBound::give_samples(Taken& taken, FaceList new_faces) {
    const bool lazy = taken.around.empty();
    taken.around.insert(taken.around.end(), new_faces.begin(), new_faces.end());
    std::vector<int> all;  // new faces and those around, when first needed
    const std::vector<Corners> around_corners = corners_of(m_, taken.around);
    std::vector<Corners> all_corners;
    for (size_t i = 0; i < taken.samples.size(); ++i) {
        const Sample& s = taken.samples[i];
        std::pair<int, double> best = nearest_face(s.q, taken.around, around_corners, taken.from[i]);
        if (lazy && best.second > std::max(limit_sq_, s.start_sq)) {
            if (all.empty()) {
                all = surrounding(new_faces);
                all.insert(all.end(), new_faces.begin(), new_faces.end());
                all_corners = corners_of(m_, all);
            }
            best = nearest_face(s.q, all, all_corners, taken.from[i]);
        }
        if (best.first != kInvalid) samples_[best.first].push_back(s);
    }
}

namespace {

//! The worst shape among \p faces: smallest Q and angle, largest aspect ratio and angle.
struct WorstShape {
    double q = std::numeric_limits<double>::infinity(), min_angle = q;
    double ar = -q, max_angle = -q;
    double sum_q = 0, sum_min_angle = 0;  // over the faces
    bool no_worse_than(const WorstShape& o) const {
        return q >= o.q && min_angle >= o.min_angle && ar <= o.ar && max_angle <= o.max_angle;
    }
};
WorstShape worst_shape(const SurfaceMesh& mesh, const std::vector<int>& faces) {
    WorstShape w;
    for (int g : faces) {
        const auto t = mesh.face_vertices(g);
        const TriangleShape s = triangle_shape(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]));
        w.q = std::min(w.q, s.q), w.min_angle = std::min(w.min_angle, s.min_angle);
        w.ar = std::max(w.ar, s.ar), w.max_angle = std::max(w.max_angle, s.max_angle);
        w.sum_q += s.q, w.sum_min_angle += s.min_angle;
    }
    return w;
}

//! Whether vertex \p v is free to move: not locked, on no constrained edge or the border.
bool is_free(const SurfaceMesh& mesh, int v) {
    bool free = !mesh.is_locked(v);
    mesh.for_each_outgoing(v, [&](int h) {
        const int e = SurfaceMesh::edge(h);
        free = free && !mesh.is_feature(e) && !mesh.is_border_edge(e);
    });
    return free;
}

//! The distance of the miss \p m now: its reference point's to \p faces (a backward miss), or its
//! edge's midpoint's or face's centroid's to the reference.
double miss_sq(const SurfaceMesh& mesh, const AabbTree& reference, const Miss& m, const std::vector<int>& faces) {
    if (m.edge != kInvalid)
        return reference
            .closest_point(0.5 *
                           (mesh.position(mesh.to_vertex(2 * m.edge)) + mesh.position(mesh.to_vertex(2 * m.edge + 1))))
            .sq_distance;
    double best = std::numeric_limits<double>::infinity();
    for (int g : faces) {
        const auto t = mesh.face_vertices(g);
        best = std::min(best, sq_distance(m.q, mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2])));
    }
    return best;
}

//! Shifts \p ends by \p step and keeps the shift unless a face turns, the faces' worst shape gets
//! worse than \p floor or their summed Q or smallest angles get lower, their points lie farther
//! from the reference than \p trigger_sq and than they did, a point of \p near (reference points
//! by the face nearest to them) lies farther from them than trigger_sq and than it did, or the
//! miss \p m gets no nearer (miss_sq() of the faces after the shift against m.sq).
bool try_shift(SurfaceMesh& mesh, const AabbTree& reference, const std::vector<int>& ends, const Vec3& step,
               double trigger_sq, const std::vector<std::vector<std::pair<Vec3, double>>>& near,
               const WorstShape& floor, const Miss& m, std::vector<char>& changed) {
    std::vector<int> faces;
    for (int v : ends)
        mesh.for_each_face_of_vertex(v, [&](int g) {
            if (std::find(faces.begin(), faces.end(), g) == faces.end()) faces.push_back(g);
        });
    for (int g : faces)
        if (changed[g]) return false;
    std::vector<Vec3> normals;
    for (int g : faces) normals.push_back(mesh.face_normal(g));
    const WorstShape shape = worst_shape(mesh, faces);
    std::vector<Vec3> from;
    for (int v : ends) from.push_back(mesh.position(v));
    auto place = [&](bool shifted) {
        for (size_t k = 0; k < ends.size(); ++k) mesh.set_position(ends[k], shifted ? from[k] + step : from[k]);
    };
    place(true);
    const WorstShape moved = worst_shape(mesh, faces);
    const double n = static_cast<double>(faces.size());
    bool keep = moved.no_worse_than(floor) && moved.sum_q >= shape.sum_q - n * kPullQualityCost &&
                moved.sum_min_angle >= shape.sum_min_angle - n * kPullAngleCostDeg &&
                miss_sq(mesh, reference, m, faces) < m.sq;
    if (keep) {  // the faces' distances before the shift, only for a shift the cheaper tests pass
        place(false);
        const double before = farthest_sq(mesh, reference, faces, trigger_sq, true);
        place(true);
        keep = farthest_sq(mesh, reference, faces, trigger_sq, true) <= std::max(before, trigger_sq);
    }
    for (size_t k = 0; k < faces.size() && keep; ++k) keep = mesh.face_normal(faces[k]).dot(normals[k]) > 0.99;
    // The faces' reference points: the others around them stay as they were.
    for (size_t k = 0; k < faces.size() && keep; ++k)
        for (const auto& [q, sq] : near[faces[k]])
            if (!any_face_within(mesh, q, faces, std::max(sq, trigger_sq))) {
                keep = false;
                break;
            }
    if (!keep) {
        for (int v : ends) mesh.set_position(v, mesh.position(v) - step);
        return false;
    }
    for (int g : faces) changed[g] = 1;
    return true;
}

//! Meets the miss \p m: the free vertices of the face or edge nearest to it shift together so
//! that m comes to kPullToBounds bounds, else one of them alone, the one nearest to m first (a
//! face's point moves by its weight of the step). See try_shift().
bool pull(SurfaceMesh& mesh, const AabbTree& reference, const Miss& m, double max_error, double trigger_sq,
          const std::vector<std::vector<std::pair<Vec3, double>>>& near, const WorstShape& floor,
          std::vector<char>& changed) {
    const double d = std::sqrt(m.sq), shift = d - kPullToBounds * max_error;
    if (!(shift > 0) || shift > kPullShiftBounds * max_error) return false;
    std::vector<int> ends;
    if (m.edge != kInvalid) {
        ends = {mesh.to_vertex(2 * m.edge), mesh.to_vertex(2 * m.edge + 1)};
    } else {
        const auto t = mesh.face_vertices(m.face);
        ends.assign(t.begin(), t.end());
    }
    ends.erase(std::remove_if(ends.begin(), ends.end(), [&](int v) { return !is_free(mesh, v); }), ends.end());
    if (ends.empty()) return false;
    std::sort(ends.begin(), ends.end(), [&](int x, int y) {
        return (mesh.position(x) - m.from).squaredNorm() < (mesh.position(y) - m.from).squaredNorm();
    });
    const Vec3 step = shift / d * (m.q - m.from);
    if (try_shift(mesh, reference, ends, step, trigger_sq, near, floor, m, changed)) return true;
    if (ends.size() == 1) return false;
    for (int v : ends)
        if (try_shift(mesh, reference, {v}, step, trigger_sq, near, floor, m, changed)) return true;
    return false;
}

}  // namespace

int pull_towards_reference(SurfaceMesh& mesh, const AabbTree& reference, const Points& V, const Faces& F,
                           const Points& reference_points, double max_error, const Progress& progress) {
    if (!(max_error > 0) || !std::isfinite(max_error) || mesh.n_faces() == 0) return 0;
    if (mesh.has_garbage()) mesh.garbage_collection();
    // The reference's points: its vertices and bends (reference_points), and points along its
    // other edges the same spacing apart. (A grid inside its faces as well changes no figure of
    // the shared meshes' table and costs a further 8 % of segment_remesh.)
    std::vector<Vec3> points;
    for (Eigen::Index i = 0; i < reference_points.rows(); ++i) points.push_back(reference_points.row(i).transpose());
    const double spacing = kReferenceSpacingBounds * max_error;
    for (const ReferenceEdge& e : reference_edges(V, F)) {
        if (e.cut > max_error) continue;  // among reference_points
        const Vec3 pa = V.row(e.a).transpose(), pb = V.row(e.b).transpose();
        const int k = static_cast<int>(std::ceil(e.length / spacing));
        for (int j = 1; j < k; ++j) points.push_back(pa + static_cast<double>(j) / k * (pb - pa));
    }
    const double trigger_sq = std::pow(kPullFromBounds * max_error, 2);
    // A pull moves a face by less than kPullShiftBounds: nearer points stay within trigger_sq.
    const double safe_sq = std::pow(std::max(0.0, kPullFromBounds - kPullShiftBounds) * max_error, 2);
    int pulled = 0;
    std::vector<char> safe(points.size(), 0);  // within safe_sq of the mesh
    std::vector<int> witness(points.size());   // for a safe point: a face within safe_sq of it
    std::vector<char> changed;                 // the faces the last round shifted
    std::vector<ClosestPoint> back;            // the mesh's edge midpoints, then centroids
    // The points' nearest points of the mesh, kept from round to round: a point skipped keeps the
    // answer of the round that found it safe (ClosestPoint() or one within safe_sq).
    std::vector<ClosestPoint> found(points.size());
    for (int round = 0; round < kPullRounds; ++round) {
        const AabbTree tree(mesh.points(), mesh.faces());
        const int nf = mesh.faces_size(), ne = mesh.edges_size();
        const int np = static_cast<int>(points.size());
        for (int first = 0; first < np; first += kSetupBlock) {
            report_progress(progress, 1);
            parallel_for(std::min(kSetupBlock, np - first), [&](int k) {
                const int i = first + k;
                // A safe point whose face within safe_sq the last round left as it was is safe still.
                if (round > 0 && safe[i] && !changed[witness[i]]) return;
                // A point that was not safe (in the last round, else the point before it on this
                // thread: the points run along the reference's edges) is likely not safe now: its
                // search alone tells, as within() is whether the nearest distance is within.
                thread_local bool last_missed = false;
                const bool likely_missed = round > 0 ? !safe[i] : last_missed;
                if (!likely_missed) {
                    const int f = tree.within_face(points[i], safe_sq);
                    if (f >= 0) {
                        safe[i] = 1, witness[i] = f, last_missed = false;
                        found[i] = ClosestPoint();
                        return;
                    }
                }
                // Nearly all lie within two bounds: that prunes the search from the start.
                found[i] = tree.closest_point(points[i], 4 * max_error * max_error);
                safe[i] = !(found[i].sq_distance > safe_sq);
                witness[i] = found[i].face;
                last_missed = !safe[i];
            });
        }
        std::vector<Miss> misses;
        std::vector<std::vector<std::pair<Vec3, double>>> near(nf);
        for (size_t i = 0; i < points.size(); ++i) {
            if (!(found[i].sq_distance > safe_sq)) continue;
            near[found[i].face].emplace_back(points[i], found[i].sq_distance);
            if (found[i].sq_distance > trigger_sq)
                misses.push_back({found[i].sq_distance, points[i], kInvalid, found[i].face, found[i].point});
        }
        // And the mesh's edge midpoints and face centroids beyond trigger_sq from the reference
        // (after the first round those of the shifted faces: the others stay where they were).
        back.resize(ne + nf);
        parallel_for(nf, [&](int f) {
            if (round > 0 && !changed[f]) return;
            back[ne + f] = ClosestPoint();
            const int h0 = mesh.halfedge_of_face(f);
            const auto t = mesh.face_vertices(f);
            const Vec3 centroid = (mesh.position(t[0]) + mesh.position(t[1]) + mesh.position(t[2])) / 3;
            if (!reference.within(centroid, trigger_sq)) back[ne + f] = reference.closest_point(centroid);
            for (int h : {h0, mesh.next(h0), mesh.prev(h0)}) {
                const int e = SurfaceMesh::edge(h), f0 = mesh.face(2 * e), f1 = mesh.face(2 * e + 1);
                if ((f0 != kInvalid ? f0 : f1) != f) continue;
                const Vec3 p = 0.5 * (mesh.position(mesh.to_vertex(2 * e)) + mesh.position(mesh.to_vertex(2 * e + 1)));
                back[e] = reference.within(p, trigger_sq) ? ClosestPoint() : reference.closest_point(p);
            }
        });
        append_misses(mesh, back, trigger_sq, misses);
        if (misses.empty()) break;
        std::sort(misses.begin(), misses.end(), [](const Miss& x, const Miss& y) { return x.sq > y.sq; });
        changed.assign(nf, 0);
        std::vector<int> all(nf);
        std::iota(all.begin(), all.end(), 0);
        const WorstShape floor = worst_shape(mesh, all);
        int done = 0;
        for (size_t i = 0; i < misses.size(); ++i) {
            if (i % kSetupBlock == 0) report_progress(progress, 1);
            if (pull(mesh, reference, misses[i], max_error, trigger_sq, near, floor, changed)) ++done;
        }
        pulled += done;
        if (done == 0) break;
    }
    return pulled;
}

}  // namespace lwr
