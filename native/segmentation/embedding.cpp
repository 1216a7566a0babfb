#include "segmentation/embedding.h"

#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "mesh/creases.h"
#include "remeshing/defaults.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

namespace lwr::segmentation_detail {

namespace {

Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); }

//! The corners of the face of halfedge h: where h starts, where it ends, and the one opposite.
struct HalfedgeTriangle {
    const Vec3& from;
    const Vec3& to;
    const Vec3& apex;
};
HalfedgeTriangle triangle_of(const SurfaceMesh& m, int h) {
    return {m.position(m.from_vertex(h)), m.position(m.to_vertex(h)), m.position(m.to_vertex(m.next(h)))};
}

Tally not_allowed() {
    Tally t;
    t.valid = false;
    return t;
}

//! An operation folds a face when its normal turns by more than this.
constexpr double kMaxNormalTurnDeg = 60.0;

//! Smallest angle of (a, b, c), or -1 if its normal turned away from `reference`.
double score_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& reference) {
    static const double cos_limit = std::cos(kMaxNormalTurnDeg * M_PI / 180.0);
    const Vec3 n = triangle_normal(a, b, c);
    const double ln = n.norm(), lr = reference.norm();
    if (ln == 0 || lr == 0 || n.dot(reference) <= cos_limit * ln * lr) return -1;
    return triangle_min_angle(a, b, c);
}

struct Crossing {
    int h;   //!< halfedge crossed
    Vec3 p;  //!< crossing point
};

struct Walk {
    bool ok = false;
    int hit_vertex = -1;  //!< the walk ran into this vertex before reaching b
    std::vector<Crossing> crossings;
};

//! Bound of the faces a straight walk between two curve vertices may cross.
constexpr int kMaxWalkSteps = 256;

//! The edges crossed by the section of the surface with the plane through a and b whose normal
//! is `n` (unit, perpendicular to b - a), walking from a towards b.
Walk walk_in_plane(const SurfaceMesh& m, int a, int b, const Vec3& n) {
    Walk w;
    const Vec3 pa = m.position(a), pb = m.position(b);
    const Vec3 d = pb - pa;
    const double eps = 1e-9 * d.norm();
    const double dd = d.squaredNorm();
    auto side = [&](int v) { return n.dot(m.position(v) - pa); };
    auto crossing = [&](int h) {
        const double f0 = side(m.from_vertex(h)), f1 = side(m.to_vertex(h));
        const double t = f0 / (f0 - f1);
        return Crossing{h, (1 - t) * m.position(m.from_vertex(h)) + t * m.position(m.to_vertex(h))};
    };

    // Start: the face around a that the plane leaves through its far edge, most towards b.
    double best = 0;
    int start_h = -1, start_vertex = -1;
    m.for_each_outgoing(a, [&](int h) {
        if (m.is_border_halfedge(h)) return;
        const int g = m.next(h);  // the edge opposite a
        const int u = m.from_vertex(g), x = m.to_vertex(g);
        for (int v : {u, x}) {
            if (std::abs(side(v)) <= eps) {
                const Vec3 q = m.position(v) - pa;
                const double c = q.dot(d) / (q.norm() * std::sqrt(dd));
                if (c > best) best = c, start_vertex = v, start_h = -1;
            }
        }
        const double fu = side(u), fx = side(x);
        if ((fu > eps && fx < -eps) || (fu < -eps && fx > eps)) {
            const Vec3 q = crossing(g).p - pa;
            const double c = q.dot(d) / (q.norm() * std::sqrt(dd));
            if (c > best) best = c, start_h = g, start_vertex = -1;
        }
    });
    if (start_vertex >= 0) {
        w.ok = true;
        w.hit_vertex = start_vertex;
        return w;
    }
    if (start_h < 0) return w;

    int g = start_h;
    for (int step = 0; step < kMaxWalkSteps; ++step) {
        const Crossing c = crossing(g);
        if ((c.p - pa).dot(d) > 1.5 * dd) return w;  // walked past b
        w.crossings.push_back(c);
        const int o = SurfaceMesh::opposite(g);
        if (m.is_border_halfedge(o)) return w;
        const int o1 = m.next(o), o2 = m.next(o1);
        const int x = m.to_vertex(o1);
        if (x == b) {
            w.ok = true;
            return w;
        }
        if (x == a) return w;
        const double fx = side(x);
        if (std::abs(fx) <= eps) {
            w.ok = true;
            w.hit_vertex = x;
            return w;
        }
        // o runs from g's to-vertex to its from-vertex; continue over the edge with a sign change.
        const double fu = side(m.from_vertex(o1));
        g = ((fu > 0) != (fx > 0)) ? o1 : o2;
    }
    return w;
}

//! A straight walk from a to b. The plane holding the mean normal of a and b comes first; where
//! that section strays (needles, folds) the planes through the curve's own midpoint between them
//! are tried, from either end, so that the chain still follows the curve.
Walk walk(const SurfaceMesh& m, int a, int b, const Vec3& curve_midpoint) {
    const Vec3 d = (m.position(b) - m.position(a)).normalized();
    const Vec3 normals[] = {(m.vertex_normal(a) + m.vertex_normal(b)).normalized().cross(d),
                            (curve_midpoint - m.position(a)).normalized().cross(d)};
    for (const Vec3& n : normals) {
        if (!(n.norm() > 1e-6)) continue;  // the plane is not defined (also catches NaN)
        const Vec3 unit = n.normalized();
        Walk w = walk_in_plane(m, a, b, unit);
        if (w.ok) return w;
        w = walk_in_plane(m, b, a, -unit);
        if (w.ok) return w;
    }
    return {};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Polyline

Vec3 Polyline::at(double s) const {
    const int n = static_cast<int>(p.size());
    const int segs = segments();
    if (closed) {
        s = std::fmod(s, static_cast<double>(segs));
        if (s < 0) s += segs;
    } else {
        s = std::clamp(s, 0.0, static_cast<double>(segs));
    }
    int i = std::min(static_cast<int>(std::floor(s)), segs - 1);
    const double u = s - i;
    return (1 - u) * p[i % n] + u * p[(i + 1) % n];
}

Polyline::Nearest Polyline::nearest(const Vec3& q, double lo, double hi) const {
    const int n = static_cast<int>(p.size());
    if (hi < lo) std::swap(lo, hi);
    Nearest best;
    best.distance = std::numeric_limits<double>::infinity();
    const int i0 = static_cast<int>(std::floor(lo));
    const int i1 = std::max(i0 + 1, static_cast<int>(std::ceil(hi)));
    for (int i = i0; i < i1; ++i) {
        const int j = ((i % n) + n) % n;
        if (!closed && j >= segments()) continue;
        const Vec3& a = p[j];
        const Vec3& b = p[(j + 1) % n];
        const Vec3 ab = b - a;
        const double l2 = ab.squaredNorm();
        double u = l2 > 0 ? (q - a).dot(ab) / l2 : 0.0;
        u = std::clamp(u, std::max(0.0, lo - i), std::min(1.0, hi - i));
        const Vec3 x = a + u * ab;
        const double dist = (x - q).norm();
        if (dist < best.distance) best = {i + u, x, dist};
    }
    return best;
}

// ---------------------------------------------------------------------------------------------
// Embedding: operations

//! A chain may follow existing edges instead of cutting through input triangles when its vertices
//! and edge midpoints stay this close to the curve, in mean edge lengths of the input (detour()).
constexpr double kDetourTolerance = 0.3;

Embedding::Embedding(SurfaceMesh& m, int n_curves, double min_angle_deg, bool quality, double snap)
    : mesh(m),
      min_angle(min_angle_deg),
      by_quality(quality),
      snap_fraction(snap),
      curve_of(m.add_property<VertexProperty<int>>("embedding:curve", -1)),
      s_of(m.add_property<VertexProperty<double>>("embedding:s")),
      pinned(m.add_property<VertexProperty<uint8_t>>("embedding:pinned")),
      moved(m.add_property<VertexProperty<uint8_t>>("embedding:moved")),
      face_changed(m.add_property<FaceProperty<uint8_t>>("embedding:changed")),
      chains(n_curves) {
    detour_tolerance = kDetourTolerance * mean_edge_length(mesh);
}

Embedding::~Embedding() {
    mesh.remove_property(curve_of);
    mesh.remove_property(s_of);
    mesh.remove_property(pinned);
    mesh.remove_property(moved);
    mesh.remove_property(face_changed);
}

void Embedding::put_on_curve(int v, int curve, double s, bool pin) {
    if (curve_of[v] < 0) {
        curve_of[v] = curve;
        s_of[v] = s;
    } else if (curve_of[v] != curve) {
        pin = true;  // a junction
    }
    if (pin) pinned[v] = 1;
    chains[curve].push_back({s, v});
}

//! Bound of the connect() calls per curve point (each inserts or joins; a few suffice).
constexpr size_t kConnectCallsPerPoint = 64;

void Embedding::connect_chains(const std::vector<Polyline>& curves, double from, double to) {
    size_t points = 0;
    for (const Polyline& line : curves) points += line.p.size();
    size_t links_done = 0, links = 0;
    for (const auto& chain : chains) links += chain.size();
    auto done_one = [&] {
        report(from + (to - from) * static_cast<double>(++links_done) / std::max<size_t>(links, 1));
    };
    connect_budget = static_cast<int>(std::min<size_t>(kConnectCallsPerPoint * (points + 16), 1 << 30));
    for (int c = 0; c < static_cast<int>(chains.size()); ++c) {
        std::vector<std::pair<double, int>> chain = chains[c];
        std::sort(chain.begin(), chain.end());
        chain.erase(
            std::unique(chain.begin(), chain.end(), [](const auto& x, const auto& y) { return x.second == y.second; }),
            chain.end());
        const int n = static_cast<int>(chain.size());
        for (int i = 0; i + 1 < n; ++i) {
            connect(curves[c], c, chain[i].second, chain[i].first, chain[i + 1].second, chain[i + 1].first);
            done_one();
        }
        if (curves[c].closed && n >= 2 && chain[n - 1].second != chain[0].second)
            connect(curves[c], c, chain[n - 1].second, chain[n - 1].first, chain[0].second,
                    chain[0].first + curves[c].segments());
    }
    report(to);
}

int common_face(const SurfaceMesh& mesh, const CurvePoint& a, const CurvePoint& b) {
    auto faces_of = [&](const CurvePoint& p) {
        std::vector<int> faces;
        if (p.on_vertex()) {
            mesh.for_each_face_of_vertex(p.vertex, [&](int f) { faces.push_back(f); });
        } else {
            const int h = mesh.find_halfedge(p.edge_v0, p.edge_v1);
            if (h < 0) return faces;
            for (int g : {h, SurfaceMesh::opposite(h)})
                if (!mesh.is_border_halfedge(g)) faces.push_back(mesh.face(g));
        }
        return faces;
    };
    const auto fa = faces_of(a), fb = faces_of(b);
    for (int f : fa)
        if (std::find(fb.begin(), fb.end(), f) != fb.end()) return f;
    return -1;
}

bool Embedding::on_crease(int v) const {
    bool sharp = false;
    mesh.for_each_outgoing(v, [&](int h) {
        const int e = SurfaceMesh::edge(h);
        sharp = sharp || (!mesh.is_feature(e) && is_sharp_edge(mesh, e, kDefaultCreaseAngleDeg));
    });
    return sharp;
}

void Embedding::mark_changed(int f) {
    if (face_changed[f]) return;
    face_changed[f] = 1;
    changed_faces.push_back(f);
}

void Embedding::move(int v, const Vec3& p) {
    mesh.set_position(v, p);
    if (!moved[v]) ++moved_count;
    moved[v] = 1;
    mesh.for_each_face_of_vertex(v, [&](int f) { mark_changed(f); });
}

int Embedding::split(int e, const Vec3& p) {
    const int v = mesh.split(e, p);
    ++added;
    mesh.for_each_face_of_vertex(v, [&](int f) { mark_changed(f); });
    return v;
}

void Embedding::flip(int e) {
    mesh.flip(e);
    for (int i = 0; i < 2; ++i) {
        const int f = mesh.face(SurfaceMesh::halfedge_of_edge(e, i));
        if (f >= 0) mark_changed(f);
    }
}

void Embedding::collapse(int h) {
    const int to = mesh.to_vertex(h);
    mesh.collapse(h);
    ++removed;
    mesh.for_each_face_of_vertex(to, [&](int f) { mark_changed(f); });
}

void Embedding::apply(const Option& o, int curve) {
    switch (o.kind) {
        case Option::Kind::Flip:
            flip(o.element);
            break;
        case Option::Kind::Move:
            move(o.element, o.point);
            put_on_curve(o.element, curve, o.s, false);
            break;
        case Option::Kind::Split:
            put_on_curve(split(o.element, o.point), curve, o.s, false);
            break;
    }
}

// ---------------------------------------------------------------------------------------------
// Embedding: predictions

bool improves(const Tally& after, const Tally& before) {
    if (!after.valid) return false;
    if (after.bad != before.bad) return after.bad < before.bad;
    return after.worst > before.worst + 1e-9;
}

void Embedding::add_new(Tally& t, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& ref0,
                        const Vec3& ref1) const {
    const double angle = std::min(score_triangle(a, b, c, ref0), score_triangle(a, b, c, ref1));
    if (angle <= 0) t.valid = false;
    if (t.valid && input_surface) {
        for (const Vec3& q : {Vec3((a + b + c) / 3), Vec3((a + b) / 2), Vec3((b + c) / 2), Vec3((c + a) / 2)})
            if (!input_surface->within(q, surface_tolerance_sq)) {
                t.valid = false;
                break;
            }
    }
    t.bad += angle < min_angle;
    t.worst = std::min(t.worst, angle);
}

void Embedding::add_face(Tally& t, int f) const {
    const auto v = mesh.face_vertices(f);
    const double angle = triangle_min_angle(mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2]));
    t.bad += face_changed[f] && angle < min_angle;
    t.worst = std::min(t.worst, angle);
}

Tally Embedding::tally_around(int v) const {
    Tally t;
    mesh.for_each_face_of_vertex(v, [&](int f) { add_face(t, f); });
    return t;
}

Tally Embedding::tally_of_edge(int e) const {
    Tally t;
    for (int i = 0; i < 2; ++i) {
        const int f = mesh.face(SurfaceMesh::halfedge_of_edge(e, i));
        if (f >= 0) add_face(t, f);
    }
    return t;
}

Tally Embedding::tally_after_move(int v, const Vec3& p) const {
    Tally t;
    mesh.for_each_outgoing(v, [&](int h) {
        if (mesh.is_border_halfedge(h)) return;
        const Vec3& b = mesh.position(mesh.to_vertex(h));
        const Vec3& c = mesh.position(mesh.to_vertex(mesh.next(h)));
        const Vec3 ref = triangle_normal(mesh.position(v), b, c);
        add_new(t, p, b, c, ref, ref);
    });
    return t;
}

Tally Embedding::tally_after_split(int e, const Vec3& p) const {
    Tally t;
    for (int i = 0; i < 2; ++i) {
        const int h = SurfaceMesh::halfedge_of_edge(e, i);
        if (mesh.is_border_halfedge(h)) continue;
        const auto [x, y, o] = triangle_of(mesh, h);
        const Vec3 ref = triangle_normal(x, y, o);
        add_new(t, x, p, o, ref, ref);
        add_new(t, p, y, o, ref, ref);
    }
    return t;
}

Tally Embedding::tally_after_flip(int e) const {
    if (!mesh.is_flip_ok(e)) return not_allowed();
    const int h0 = SurfaceMesh::halfedge_of_edge(e, 0), h1 = SurfaceMesh::halfedge_of_edge(e, 1);
    const auto [x, y, o0] = triangle_of(mesh, h0);
    const Vec3& o1 = triangle_of(mesh, h1).apex;
    const Vec3 ref0 = triangle_normal(x, y, o0), ref1 = triangle_normal(y, x, o1);
    // Each new face must keep the orientation of both old ones.
    Tally t;
    add_new(t, x, o1, o0, ref0, ref1);
    add_new(t, o1, y, o0, ref0, ref1);
    return t;
}

Tally Embedding::tally_after_collapse(int h) const {
    if (!mesh.is_collapse_ok(h)) return not_allowed();
    Tally t;
    const int v0 = mesh.from_vertex(h), v1 = mesh.to_vertex(h);
    const Vec3& p = mesh.position(v1);
    mesh.for_each_outgoing(v0, [&](int g) {
        if (mesh.is_border_halfedge(g)) return;
        const int b = mesh.to_vertex(g), c = mesh.to_vertex(mesh.next(g));
        if (b == v1 || c == v1) return;  // this face disappears
        const Vec3 ref = triangle_normal(mesh.position(v0), mesh.position(b), mesh.position(c));
        add_new(t, p, mesh.position(b), mesh.position(c), ref, ref);
    });
    return t;
}

double Embedding::shortest_edge_around(int v) const {
    double shortest = std::numeric_limits<double>::infinity();
    mesh.for_each_outgoing(v, [&](int h) {
        shortest = std::min(shortest, mesh.edge_length(SurfaceMesh::edge(h)));
        if (!mesh.is_border_halfedge(h))
            shortest = std::min(shortest, mesh.edge_length(SurfaceMesh::edge(mesh.next(h))));
    });
    return shortest;
}

Option Embedding::option(Option::Kind kind, int element, const Vec3& point, double s) const {
    switch (kind) {
        case Option::Kind::Flip:
            return {kind, element, point, s, tally_of_edge(element), tally_after_flip(element)};
        case Option::Kind::Move:
            return {kind, element, point, s, tally_around(element), tally_after_move(element, point)};
        case Option::Kind::Split:
            return {kind, element, point, s, tally_of_edge(element), tally_after_split(element, point)};
    }
    return {};
}

int Embedding::choose(const std::vector<Option>& options) const {
    int best = -1;
    auto added = [&](int i) { return options[i].after.bad - options[i].before.bad; };
    for (int i = 0; i < static_cast<int>(options.size()); ++i) {
        const Tally& t = options[i].after;
        if (!t.valid) continue;
        if (!by_quality || t.bad == 0) return i;
        if (best < 0 || added(i) < added(best) || (added(i) == added(best) && t.worst > options[best].after.worst))
            best = i;
    }
    return best;
}

// ---------------------------------------------------------------------------------------------
// Embedding: joining two curve vertices

//! Cost factor of an existing chain edge on a detour (an edge of the input costs 1).
constexpr double kChainEdgeCost = 0.25;
//! Bound of the vertices the search for a detour visits.
constexpr int kMaxDetourVisits = 256;

std::vector<int> Embedding::detour(const Polyline& curve, int c, int a, double sa, int b, double sb) const {
    auto near = [&](const Vec3& q) { return curve.nearest(q, sa, sb).distance < detour_tolerance; };
    // Dijkstra over edge lengths from a, through vertices near the curve and not on another curve.
    std::unordered_map<int, std::pair<double, int>> reached;  // vertex -> (distance, previous)
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    reached[a] = {0.0, -1};
    queue.push({0.0, a});
    int visits = 0;
    while (!queue.empty() && visits < kMaxDetourVisits) {
        // Named copies, not a structured binding: C++17 lambdas cannot capture one (clang).
        const double d = queue.top().first;
        const int v = queue.top().second;
        queue.pop();
        if (d > reached[v].first) continue;
        ++visits;
        if (v == b) break;
        mesh.for_each_outgoing(v, [&](int h) {
            const int w = mesh.to_vertex(h);
            if (w != b && ((curve_of[w] >= 0 && curve_of[w] != c) || !near(mesh.position(w)))) return;
            // Chain edges of this curve are preferred (a curve running back along itself keeps one
            // chain); those of another curve are not crossed lengthwise.
            const bool chain = mesh.is_feature(SurfaceMesh::edge(h));
            if (chain && (curve_of[v] != c || curve_of[w] != c)) return;
            if (!near(0.5 * (mesh.position(v) + mesh.position(w)))) return;
            const double dw = d + (chain ? kChainEdgeCost : 1.0) * mesh.edge_length(SurfaceMesh::edge(h));
            const auto it = reached.find(w);
            if (it != reached.end() && it->second.first <= dw) return;
            reached[w] = {dw, v};
            queue.push({dw, w});
        });
    }
    std::vector<int> path;
    if (!reached.count(b)) return path;
    for (int v = b; v >= 0; v = reached[v].second) path.push_back(v);
    std::reverse(path.begin(), path.end());
    return path;
}

//! Bound of the recursion that splits a link between two curve vertices.
constexpr int kMaxConnectDepth = 48;
//! Farthest translation onto the curve, as a share of the shortest edge around the vertex, when
//! nothing nearer keeps the angles.
constexpr double kFarMoveFraction = 0.5;

void Embedding::connect(const Polyline& curve, int c, int a, double sa, int b, double sb, int depth) {
    if (a == b) return;
    const int h = mesh.find_halfedge(a, b);
    if (h >= 0) {
        mesh.set_feature(SurfaceMesh::edge(h), true);
        return;
    }
    const Walk w =
        depth <= kMaxConnectDepth && --connect_budget >= 0 ? walk(mesh, a, b, curve.at(0.5 * (sa + sb))) : Walk{};
    if (!w.ok) {
        ++gaps;
        return;
    }
    // Keeps a new curve vertex strictly between a and b along the curve.
    const double margin = 1e-6 * (sb - sa);
    auto on_curve_near = [&](const Vec3& q) { return curve.nearest(q, sa + margin, sb - margin); };
    auto recurse = [&](int x, double sx) {
        connect(curve, c, a, sa, x, sx, depth + 1);
        connect(curve, c, x, sx, b, sb, depth + 1);
    };

    if (w.hit_vertex >= 0) {
        const int x = w.hit_vertex;
        if (on_curve(x)) pinned[x] = 1;  // a junction with another curve
        const auto near = on_curve_near(mesh.position(x));
        put_on_curve(x, c, near.s, false);
        recurse(x, near.s);
        return;
    }

    // A crossed constrained edge belongs to another curve: the crossing becomes a junction.
    const int k = static_cast<int>(w.crossings.size());
    int j = (k - 1) / 2;
    for (int i = 0; i < k; ++i) {
        if (mesh.is_feature(SurfaceMesh::edge(w.crossings[i].h))) {
            j = i;
            break;
        }
    }
    const Crossing& x = w.crossings[j];
    const int e = SurfaceMesh::edge(x.h);
    const auto near = on_curve_near(x.p);

    // An end of the crossed edge already on a curve and near this one (a curve that wiggles back,
    // or touches another): the chain goes through it.
    for (int v : {mesh.from_vertex(x.h), mesh.to_vertex(x.h)}) {
        if (!on_curve(v)) continue;
        const auto target = on_curve_near(mesh.position(v));
        if (target.distance >= snap_fraction * shortest_edge_around(v)) continue;
        put_on_curve(v, c, target.s, false);
        recurse(v, target.s);
        return;
    }
    if (mesh.is_feature(e)) {
        const int v = split(e, x.p);
        put_on_curve(v, c, near.s, true);
        recurse(v, near.s);
        return;
    }

    // In order of preference: flip, translate a near end of the crossed edge, split it; and when
    // none of these keeps the angles, translate an end from farther away.
    std::vector<Option> options, far_moves;
    // A crease is never flipped: the flipped edge would cut through the solid.
    if (k == 1 && !is_sharp_edge(mesh, e, kDefaultCreaseAngleDeg)) options.push_back(option(Option::Kind::Flip, e));
    if (by_quality) {
        for (int v : {mesh.from_vertex(x.h), mesh.to_vertex(x.h)}) {
            if (!movable(v)) continue;
            const auto target = on_curve_near(mesh.position(v));
            const double shortest = shortest_edge_around(v);
            if (target.distance >= kFarMoveFraction * shortest) continue;
            auto& list = target.distance < snap_fraction * shortest ? options : far_moves;
            list.push_back(option(Option::Kind::Move, v, target.point, target.s));
        }
        // On a crease only at the crossing itself: the curve's nearest point is off the crease.
        if (!is_sharp_edge(mesh, e, kDefaultCreaseAngleDeg))
            options.push_back(option(Option::Kind::Split, e, near.point, near.s));
    }
    options.push_back(option(Option::Kind::Split, e, x.p, near.s));
    options.insert(options.end(), far_moves.begin(), far_moves.end());
    const int pick = choose(options);
    // Cutting through would make bad triangles (the curve runs through slivers): follow existing
    // edges near the curve instead, leaving the triangles as they are.
    if (by_quality && adds_bad(options, pick)) {
        const std::vector<int> path = detour(curve, c, a, sa, b, sb);
        if (!path.empty()) {
            for (size_t i = 0; i + 1 < path.size(); ++i) {
                const int v = path[i + 1];
                if (v != b) {
                    if (on_curve(v)) pinned[v] = 1;  // shared with another stretch of this curve
                    put_on_curve(v, c, on_curve_near(mesh.position(v)).s, false);
                }
                mesh.set_feature(SurfaceMesh::edge(mesh.find_halfedge(path[i], v)), true);
            }
            return;
        }
    }
    if (pick < 0) {
        ++gaps;
        return;
    }
    const Option& o = options[pick];
    if (o.kind == Option::Kind::Flip) {
        flip(e);
        connect(curve, c, a, sa, b, sb, depth + 1);
        return;
    }
    const int before = mesh.vertices_size();
    apply(o, c);
    const int v = o.kind == Option::Kind::Move ? o.element : before;
    recurse(v, o.s);
}

// ---------------------------------------------------------------------------------------------
// EdgePointInserter

EdgePointInserter::Place EdgePointInserter::locate(const SurfaceMesh& mesh, int v0, int v1, double t) const {
    if (v0 > v1) std::swap(v0, v1), t = 1 - t;
    int lo = v0, hi = v1;
    const auto it = inserted_.find({v0, v1});
    if (it != inserted_.end()) {
        double tlo = 0, thi = 1;
        for (const auto& [ti, vi] : it->second) {
            if (std::abs(ti - t) < 1e-12) return {-1, vi};
            if (ti < t && ti > tlo) tlo = ti, lo = vi;
            if (ti > t && ti < thi) thi = ti, hi = vi;
        }
    }
    const int h = mesh.find_halfedge(lo, hi);
    return {h >= 0 ? SurfaceMesh::edge(h) : -1, -1};
}

void EdgePointInserter::record(int v0, int v1, double t, int v) {
    if (v0 > v1) std::swap(v0, v1), t = 1 - t;
    inserted_[{v0, v1}].push_back({t, v});
}

}  // namespace lwr::segmentation_detail
