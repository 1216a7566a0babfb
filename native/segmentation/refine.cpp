// The paper's refinement (Khan et al. 2018, Sec. 3.2): the curve is embedded with as few new
// vertices and as little change to the triangles as possible.
#include "segmentation/embedding.h"

#include "measures/triangle_quality.h"
#include "mesh/creases.h"
#include "remeshing/defaults.h"
#include "spatial/aabb_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lwr::segmentation_detail {

namespace {

//! Longest stretch of curve (in curve points) between two chain vertices before connect(): the
//! straight walk between them must follow the curve.
constexpr double kMaxChainGap = 6.0;
//! Smoothing passes along the curve (each moves every boundary vertex at most once).
constexpr int kSmoothingPasses = 5;

double face_min_angle(const SurfaceMesh& m, int f) {
    const auto t = m.face_vertices(f);
    return triangle_min_angle(m.position(t[0]), m.position(t[1]), m.position(t[2]));
}

//! (1) Vertex translation: a vertex of a face the curve runs through moves onto its nearest
//! curve point when it is the nearest of its one-ring to that point, closer than snap_fraction of
//! the shortest edge around it, and no angle below min_angle results.
void translate_vertices(Embedding& emb, const std::vector<Curve>& curves, const std::vector<Polyline>& lines) {
    SurfaceMesh& m = emb.mesh;
    struct Target {
        int curve = -1;
        double s = 0, distance = std::numeric_limits<double>::infinity(), ratio = 0;
        Vec3 p;
    };
    std::vector<Target> target(m.vertices_size());
    std::vector<int> candidates;
    for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
        for (int i = 0; i < lines[c].segments(); ++i) {
            const int j = (i + 1) % static_cast<int>(curves[c].points.size());
            const int f = common_face(m, curves[c].points[i], curves[c].points[j]);
            for (int v : m.face_vertices(f)) {
                const auto near = lines[c].nearest(m.position(v), i, i + 1);
                Target& t = target[v];
                if (t.curve < 0) candidates.push_back(v);
                if (near.distance < t.distance) t = {c, near.s, near.distance, 0, near.point};
            }
        }
    }
    for (int v : candidates) target[v].ratio = target[v].distance / emb.shortest_edge_around(v);
    std::sort(candidates.begin(), candidates.end(), [&](int a, int b) { return target[a].ratio < target[b].ratio; });

    for (int v : candidates) {
        const Target& t = target[v];
        if (!emb.movable(v) || t.distance >= emb.snap_fraction * emb.shortest_edge_around(v)) continue;
        bool nearest = true;
        m.for_each_outgoing(v, [&](int h) {
            if ((m.position(m.to_vertex(h)) - t.p).norm() < t.distance) nearest = false;
        });
        if (!nearest || emb.tally_after_move(v, t.p).angle() < emb.min_angle) continue;
        emb.move(v, t.p);
        emb.put_on_curve(v, t.curve, t.s, false);
    }
}

//! Puts one of the curve points `indices` (in order of preference) on the mesh: translates an end
//! of its edge onto it or splits the edge there, whichever keeps the angles best. Returns the
//! vertex now at the point, or -1.
int place_point(Embedding& emb, EdgePointInserter& inserter, const Curve& curve, const Polyline& line, int c,
                const std::vector<int>& indices) {
    SurfaceMesh& m = emb.mesh;
    std::vector<Option> options;
    std::vector<int> index_of;
    std::vector<std::pair<int, int>> crossed;  // (curve point, edge holding it)
    for (int i : indices) {
        const CurvePoint& p = curve.points[i];
        if (p.on_vertex()) return p.vertex;  // pinned already
        const auto place = inserter.locate(m, p.edge_v0, p.edge_v1, p.t);
        if (place.vertex >= 0) {
            emb.put_on_curve(place.vertex, c, i, false);
            return place.vertex;
        }
        if (place.edge < 0) continue;
        const Vec3& q = line.p[i];
        const int h = SurfaceMesh::halfedge_of_edge(place.edge, 0);
        for (int v : {m.from_vertex(h), m.to_vertex(h)}) {
            if (emb.movable(v) && (m.position(v) - q).norm() < emb.snap_fraction * emb.shortest_edge_around(v))
                options.push_back(emb.option(Option::Kind::Move, v, q, i));
        }
        options.push_back(emb.option(Option::Kind::Split, place.edge, q, i));
        index_of.resize(options.size(), i);
        crossed.push_back({i, place.edge});
    }
    const int pick = emb.choose(options);
    // Every choice would make bad triangles (the curve runs through slivers): an end of a crossed
    // edge near the curve joins the chain where it is, leaving the triangles as they are.
    if (adds_bad(options, pick)) {
        for (const auto& [i, e] : crossed) {
            for (int k = 0; k < 2; ++k) {
                const int v = m.to_vertex(SurfaceMesh::halfedge_of_edge(e, k));
                const auto near = line.nearest(m.position(v), i - 1, i + 1);
                if (emb.on_curve(v) || near.distance >= emb.detour_tolerance) continue;
                emb.put_on_curve(v, c, near.s, false);
                return v;
            }
        }
    }
    if (pick < 0) return -1;
    const Option& o = options[pick];
    const int before = m.vertices_size();
    emb.apply(o, c);
    if (o.kind == Option::Kind::Move) return o.element;
    const CurvePoint& p = curve.points[index_of[pick]];
    inserter.record(p.edge_v0, p.edge_v1, p.t, before);
    return before;
}

//! Open curves get vertices at both ends; every stretch longer than kMaxChainGap gets one inside,
//! at the curve point nearest its middle that keeps the angles.
void seed_chains(Embedding& emb, const std::vector<Curve>& curves, const std::vector<Polyline>& lines) {
    EdgePointInserter inserter;
    for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
        const int n = static_cast<int>(curves[c].points.size());
        const int segs = lines[c].segments();
        if (!curves[c].closed) {
            for (int end : {0, n - 1}) {
                const int v = place_point(emb, inserter, curves[c], lines[c], c, {end});
                if (v >= 0) emb.pinned[v] = 1;
            }
        } else if (emb.chains[c].empty()) {
            place_point(emb, inserter, curves[c], lines[c], c, {0});
        }
        for (int round = 0; round < n; ++round) {
            auto chain = emb.chains[c];
            std::sort(chain.begin(), chain.end());
            if (chain.empty()) break;
            if (curves[c].closed) chain.push_back({chain.front().first + segs, chain.front().second});
            int seeded = 0;
            for (size_t k = 0; k + 1 < chain.size(); ++k) {
                const double s0 = chain[k].first, s1 = chain[k + 1].first;
                if (s1 - s0 <= kMaxChainGap) continue;
                // Indices strictly inside the gap, nearest the middle first.
                std::vector<int> inside;
                for (int i = static_cast<int>(std::floor(s0)) + 1; i < s1; ++i) inside.push_back(i);
                const double mid = 0.5 * (s0 + s1);
                std::stable_sort(inside.begin(), inside.end(),
                                 [&](int x, int y) { return std::abs(x - mid) < std::abs(y - mid); });
                for (int& i : inside) i %= n;
                const size_t before = emb.chains[c].size();
                place_point(emb, inserter, curves[c], lines[c], c, inside);
                seeded += emb.chains[c].size() > before;
            }
            if (!seeded) break;
        }
    }
}

bool slide_along_curve(Embedding& emb, const std::vector<Polyline>& lines, int v);

//! Moves a vertex off the curve towards the centroid of its one-ring, staying on the faces around
//! it (so the surface barely moves), to the tried place that raises the smallest angle around it.
//! False if v may not move or nothing improves.
bool relax_off_curve(Embedding& emb, int v) {
    SurfaceMesh& m = emb.mesh;
    if (!emb.movable(v)) return false;
    Vec3 centroid = Vec3::Zero();
    int n = 0;
    m.for_each_outgoing(v, [&](int h) { centroid += m.position(m.to_vertex(h)), ++n; });
    const Vec3 start = m.position(v), step = centroid / n - start;
    // The nearest point of the ring's faces (as they are before the move) to a target.
    auto on_ring = [&](const Vec3& q) {
        Vec3 best = start, bary;
        double best_sq = std::numeric_limits<double>::infinity();
        m.for_each_outgoing(v, [&](int h) {
            if (m.is_border_halfedge(h)) return;
            const Vec3 p = closest_point_on_triangle(q, start, m.position(m.to_vertex(h)),
                                                     m.position(m.to_vertex(m.next(h))), bary);
            if ((p - q).squaredNorm() < best_sq) best_sq = (p - q).squaredNorm(), best = p;
        });
        return best;
    };
    Tally best = emb.tally_around(v);
    Vec3 best_p = start;
    for (double t : {1.0, 0.5, 0.25}) {
        const Vec3 p = on_ring(start + t * step);
        const Tally after = emb.tally_after_move(v, p);
        if (improves(after, best)) best = after, best_p = p;
    }
    if (best_p == start) return false;
    emb.move(v, best_p);
    return true;
}

//! (5) Small angles that the embedding made next to the curve: slide its curve vertices along
//! the curve, flip or collapse them away.
void remove_small_angles(Embedding& emb, const std::vector<Polyline>& lines, int max_rounds, double from, double to) {
    SurfaceMesh& m = emb.mesh;
    auto improve = [&](int f) {
        for (int v : m.face_vertices(f))
            if (slide_along_curve(emb, lines, v) && face_min_angle(m, f) >= emb.min_angle) return true;
        const int h0 = m.halfedge_of_face(f);
        int h = h0;
        do {
            const int e = SurfaceMesh::edge(h);
            if (!m.is_feature(e) && !is_sharp_edge(m, e, kDefaultCreaseAngleDeg) &&
                improves(emb.tally_after_flip(e), emb.tally_of_edge(e))) {
                emb.flip(e);
                return true;
            }
            h = m.next(h);
        } while (h != h0);
        for (int v : m.face_vertices(f))
            if (relax_off_curve(emb, v)) return true;
        // Collapse a vertex of f, the collapse that improves most: an off-curve vertex into any
        // neighbour over a free edge, a curve vertex only along its own chain.
        int best = -1, best_gain = 0;
        Tally best_after;
        for (int from : m.face_vertices(f)) {
            if (emb.pinned[from] || m.is_border_vertex(from)) continue;
            const Tally before = emb.tally_around(from);
            const bool crease = emb.on_crease(from);
            m.for_each_outgoing(from, [&](int g) {
                const int to = m.to_vertex(g);
                const bool chain_edge = m.is_feature(SurfaceMesh::edge(g));
                // A crease vertex only along its crease (else the crease is cut).
                if (crease && !is_sharp_edge(m, SurfaceMesh::edge(g), kDefaultCreaseAngleDeg)) return;
                if (emb.on_curve(from) != chain_edge) return;
                if (chain_edge && emb.curve_of[to] != emb.curve_of[from]) return;
                const Tally after = emb.tally_after_collapse(g);
                if (!improves(after, before)) return;
                const int gain = before.bad - after.bad;
                if (best < 0 || gain > best_gain || (gain == best_gain && after.worst > best_after.worst))
                    best = g, best_gain = gain, best_after = after;
            });
        }
        if (best < 0) return false;
        emb.collapse(best);
        return true;
    };
    for (int round = 0; round < max_rounds; ++round) {
        int changed = 0;
        // Faces that improve() changes join the list and are visited in the next round.
        const size_t n = emb.changed_faces.size();
        for (size_t i = 0; i < n; ++i) {
            const int f = emb.changed_faces[i];
            if (m.is_deleted_face(f)) continue;
            const auto t = m.face_vertices(f);
            if (!emb.on_curve(t[0]) && !emb.on_curve(t[1]) && !emb.on_curve(t[2])) continue;
            if (face_min_angle(m, f) < emb.min_angle) changed += improve(f);
            if ((i & 1023) == 1023) emb.report(from + (to - from) * (round + double(i) / n) / max_rounds);
        }
        emb.report(from + (to - from) * (round + 1.0) / max_rounds);
        if (!changed) break;
    }
    emb.report(to);
}

//! Slides curve vertex v along its curve, between its two chain neighbours, to the tried place
//! that raises the smallest angle around it most. False if v is not free or nothing improves.
bool slide_along_curve(Embedding& emb, const std::vector<Polyline>& lines, int v) {
    SurfaceMesh& m = emb.mesh;
    if (!emb.on_curve(v) || emb.pinned[v] || m.is_border_vertex(v) || emb.on_crease(v)) return false;
    const int c = emb.curve_of[v];
    std::vector<int> neighbours;
    m.for_each_outgoing(v, [&](int h) {
        if (m.is_feature(SurfaceMesh::edge(h))) neighbours.push_back(m.to_vertex(h));
    });
    if (neighbours.size() != 2 || emb.curve_of[neighbours[0]] != c || emb.curve_of[neighbours[1]] != c) return false;
    const Polyline& line = lines[c];
    const double sv = emb.s_of[v];
    auto unwrap = [&](double s) {
        if (!line.closed) return s;
        const double segs = line.segments();
        return s - segs * std::round((s - sv) / segs);  // one step: no loop that a bad s could stall
    };
    const double s0 = unwrap(emb.s_of[neighbours[0]]), s1 = unwrap(emb.s_of[neighbours[1]]);
    Tally best = emb.tally_around(v);
    double best_s = sv;
    for (double target : {s0, s1, 0.5 * (s0 + s1)}) {
        for (double step : {1.0, 0.7, 0.5, 0.35, 0.2, 0.1}) {
            if (target != 0.5 * (s0 + s1) && step > 0.5) continue;  // not onto a neighbour
            const double s = sv + step * (target - sv);
            const Tally after = emb.tally_after_move(v, line.at(s));
            if (improves(after, best)) best = after, best_s = s;
        }
    }
    if (best_s == sv) return false;
    emb.move(v, line.at(best_s));
    emb.s_of[v] = best_s;
    return true;
}

//! (6) Slides every free curve vertex along its curve while that raises the angles around it.
void smooth_boundary(Embedding& emb, const std::vector<Polyline>& lines, int max_rounds) {
    SurfaceMesh& m = emb.mesh;
    // Each pass visits the curve vertices whose ring a slide changed in the pass before.
    std::vector<int> visit, next;
    std::vector<uint8_t> queued(m.vertices_size(), 0);
    for (int v = 0; v < m.vertices_size(); ++v)
        if (!m.is_deleted_vertex(v) && emb.on_curve(v)) visit.push_back(v);
    for (int pass = 0; pass < std::min(kSmoothingPasses, max_rounds) && !visit.empty(); ++pass) {
        next.clear();
        for (int v : visit) {
            if (m.is_deleted_vertex(v) || !slide_along_curve(emb, lines, v)) continue;
            m.for_each_outgoing(v, [&](int h) {
                const int w = m.to_vertex(h);
                if (emb.on_curve(w) && !queued[w]) queued[w] = 1, next.push_back(w);
            });
            if (!queued[v]) queued[v] = 1, next.push_back(v);
        }
        for (int v : next) queued[v] = 0;
        visit.swap(next);
    }
}

}  // namespace

void refine(Embedding& emb, const std::vector<Curve>& curves, const std::vector<Polyline>& lines,
            const SegmentOptions& options) {
    // Curve points at input vertices stay on the curve but may slide along it, except the
    // control vertices, which stay where the user picked them, and the ends of an open curve.
    for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
        const int n = static_cast<int>(curves[c].points.size());
        std::vector<uint8_t> control(n, 0);
        for (int i : curves[c].control_points)
            if (i >= 0 && i < n) control[i] = 1;
        for (int i = 0; i < n; ++i)
            if (curves[c].points[i].on_vertex())
                emb.put_on_curve(curves[c].points[i].vertex, c, i,
                                 control[i] || (!curves[c].closed && (i == 0 || i == n - 1)));
    }
    // Shares of the progress: guesses from timings, the connection and clean-up take most.
    emb.report(0);
    translate_vertices(emb, curves, lines);
    emb.report(0.1);
    seed_chains(emb, curves, lines);
    emb.report(0.2);
    emb.connect_chains(lines, 0.2, 0.6);
    remove_small_angles(emb, lines, options.max_rounds, 0.6, 0.8);
    if (options.smooth) {
        smooth_boundary(emb, lines, options.max_rounds);
        emb.report(0.9);
        // A slide may raise a small angle without clearing it; the clean-up finishes it.
        remove_small_angles(emb, lines, options.max_rounds, 0.9, 1.0);
    }
    emb.report(1);
}

}  // namespace lwr::segmentation_detail
