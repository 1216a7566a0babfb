#include "spatial/aabb_tree.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

// The box tests are the queries' inner loop: the compiler would otherwise call them.
#if defined(__GNUC__) || defined(__clang__)
#define LWR_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define LWR_ALWAYS_INLINE inline
#endif

namespace lwr {
namespace {

constexpr int kLeafSize = 4;
// Every split leaves each side at least a quarter of the range (median splits halve it), so
// depth <= log(INT_MAX / 3) / log(4 / 3) + 1 < 80 and a DFS stack never holds more than depth + 1
// entries.
constexpr int kStackSize = 80;
// A middle split whose smaller side would hold less than this fraction of the range is a
// median split instead (it bounds the depth).
constexpr int kMinSideFraction = 4;

// Outward rounding to float, so that the float box contains the double one.
float float_below(double x) {
    const float f = static_cast<float>(x);
    return f > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float float_above(double x) {
    const float f = static_cast<float>(x);
    return f < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

LWR_ALWAYS_INLINE double box_sq_distance(const Vec3& q, const float* lo, const float* hi) {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
        const double e = q[k] < lo[k] ? lo[k] - q[k] : q[k] > hi[k] ? q[k] - hi[k] : 0.0;
        d += e * e;
    }
    return d;
}

// The box of child \p side (0 or 1) of a pair, as the scalar tests take it.
template <class Children>
LWR_ALWAYS_INLINE void child_box(const Children& c, int side, float lo[3], float hi[3]) {
    for (int k = 0; k < 3; ++k) lo[k] = c.lo[k][side], hi[k] = c.hi[k][side];
}

// box_sq_distance() of a pair's two boxes at once, branch free, with the same roundings
// (max(lo - q, q - hi, 0) is the scalar's per-axis gap, as lo <= hi).
template <class Children>
LWR_ALWAYS_INLINE void sibling_sq_distances(const Vec3& q, const Children& c, double& d0, double& d1) {
#if defined(__SSE2__) || defined(_M_X64)
    __m128d s = _mm_setzero_pd();
    for (int k = 0; k < 3; ++k) {
        const __m128d lo = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(c.lo[k]))));
        const __m128d hi = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(c.hi[k]))));
        const __m128d qk = _mm_set1_pd(q[k]);
        const __m128d e = _mm_max_pd(_mm_max_pd(_mm_sub_pd(lo, qk), _mm_sub_pd(qk, hi)), _mm_setzero_pd());
        s = _mm_add_pd(s, _mm_mul_pd(e, e));
    }
    d0 = _mm_cvtsd_f64(s);
    d1 = _mm_cvtsd_f64(_mm_unpackhi_pd(s, s));
#else
    float lo[3], hi[3];
    child_box(c, 0, lo, hi);
    d0 = box_sq_distance(q, lo, hi);
    child_box(c, 1, lo, hi);
    d1 = box_sq_distance(q, lo, hi);
#endif
}

// box_sq_distance() of one triangle's float box, branch free (x and y in one SSE2 step): a
// lower bound of the distance to the triangle, at most the one of its double box.
template <class Box>
LWR_ALWAYS_INLINE double triangle_box_sq_distance(const Vec3& q, const Box& box) {
#if defined(__SSE2__) || defined(_M_X64)
    const __m128d lo = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(box.lo))));
    const __m128d hi = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(box.hi))));
    const __m128d qxy = _mm_loadu_pd(q.data());
    const __m128d e = _mm_max_pd(_mm_max_pd(_mm_sub_pd(lo, qxy), _mm_sub_pd(qxy, hi)), _mm_setzero_pd());
    const __m128d s = _mm_mul_pd(e, e);
    const double ez = std::max(std::max(box.lo[2] - q[2], q[2] - box.hi[2]), 0.0);
    return (_mm_cvtsd_f64(s) + _mm_cvtsd_f64(_mm_unpackhi_pd(s, s))) + ez * ez;
#else
    return box_sq_distance(q, box.lo, box.hi);
#endif
}

// Closest point of segment ab to p as the weight t of b.
double closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    return len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
}

// A triangle with no area: the best of its three edges.
Vec3 closest_on_degenerate(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& bary) {
    const Vec3* v[3] = {&a, &b, &c};
    double best = std::numeric_limits<double>::infinity();
    Vec3 result = a;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const double t = closest_on_segment(p, *v[i], *v[j]);
        const Vec3 x = (1 - t) * *v[i] + t * *v[j];
        const double d = (x - p).squaredNorm();
        if (d < best) {
            best = d;
            result = x;
            bary.setZero();
            bary[i] = 1 - t;
            bary[j] += t;
        }
    }
    return result;
}

// Where the ray o + t d enters box [lo, hi] within t in [0, t_max], or +inf when it misses it.
// inv holds 1 / d per axis, 0 where d is 0 (the ray is parallel to that pair of slabs).
double ray_box_entry(const Vec3& o, const Vec3& d, const Vec3& inv, const float* lo, const float* hi, double t_max) {
    // The far end is widened by a few roundings, so a ray grazing a face of the box still enters.
    constexpr double kWiden = 1 + 4 * std::numeric_limits<double>::epsilon();
    double t0 = 0, t1 = t_max;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0) {
            if (o[k] < lo[k] || o[k] > hi[k]) return std::numeric_limits<double>::infinity();
            continue;
        }
        double a = (lo[k] - o[k]) * inv[k], b = (hi[k] - o[k]) * inv[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b * kWiden);
        if (t0 > t1) return std::numeric_limits<double>::infinity();
    }
    return t0;
}

// Per thread: the tree and slot of the last closest-point or within() answer, for a few trees
// (callers alternate between two: a reference and the mesh that follows it).
struct LastAnswer {
    unsigned tree = 0;
    int slot = -1;
};
constexpr unsigned kLastAnswers = 4;
thread_local LastAnswer last_answers[kLastAnswers];
std::atomic<unsigned> tree_count{0};

}  // namespace

bool ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b, const Vec3& c, double& t,
                  Vec3& bary) {
    const Vec3 e1 = b - a, e2 = c - a;
    const Vec3 p = direction.cross(e2);
    const double det = e1.dot(p);
    if (!(std::abs(det) > 0)) return false;  // no area, or the ray lies in the triangle's plane
    const double inv = 1 / det;
    const Vec3 s = origin - a;
    const double u = s.dot(p) * inv;
    if (!(u >= 0 && u <= 1)) return false;
    const Vec3 q = s.cross(e1);
    const double v = direction.dot(q) * inv;
    if (!(v >= 0 && u + v <= 1)) return false;
    const double hit = e2.dot(q) * inv;
    if (!(hit >= 0) || !std::isfinite(hit)) return false;
    t = hit;
    bary = Vec3(1 - u - v, u, v);
    return true;
}

namespace {
// closest_point_on_triangle(), inlined into the queries' leaf tests (their hottest call).
LWR_ALWAYS_INLINE Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& bary) {
    // Ericson's region tests: a vertex region gives corner i, an edge region the point at t from
    // corner i towards corner j.
    const Vec3* corner[3] = {&a, &b, &c};
    auto at_corner = [&](int i) {
        bary = Vec3::Zero();
        bary[i] = 1;
        return *corner[i];
    };
    auto on_edge = [&](int i, int j, double t) {
        bary = Vec3::Zero();
        bary[i] = 1 - t;
        bary[j] = t;
        return Vec3(*corner[i] + t * (*corner[j] - *corner[i]));
    };
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return at_corner(0);
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return at_corner(1);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return on_edge(0, 1, d1 / (d1 - d3));
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return at_corner(2);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return on_edge(0, 2, d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return on_edge(1, 2, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    // Interior. The sum is |ab x ac|^2, zero (or rounded below) only for a degenerate triangle.
    const double sum = va + vb + vc;
    if (!(sum > 0)) return closest_on_degenerate(p, a, b, c, bary);
    const double v = vb / sum, w = vc / sum;
    bary = Vec3(1 - v - w, v, w);
    return a + ab * v + ac * w;
}
}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& bary) {
    return closest_on_triangle(p, a, b, c, bary);
}

AabbTree::AabbTree(const Points& V, const Faces& F, Split split) : id_(++tree_count) {
    const Eigen::Index m = F.rows();
    if (m == 0) throw std::invalid_argument("AabbTree: the mesh has no faces");
    if (m > std::numeric_limits<int>::max() / 3) throw std::invalid_argument("AabbTree: too many faces");
    for (Eigen::Index t = 0; t < m; ++t)
        for (int k = 0; k < 3; ++k) {
            const int i = F(t, k);
            if (i < 0 || i >= V.rows())
                throw std::invalid_argument("AabbTree: face " + std::to_string(t) + ": vertex index " +
                                            std::to_string(i) + " out of range (" + std::to_string(V.rows()) +
                                            " vertices)");
            if (!V.row(i).allFinite())
                throw std::invalid_argument("AabbTree: vertex " + std::to_string(i) + " is not finite");
        }

    std::vector<Vec3> centroid(m);
    for (Eigen::Index t = 0; t < m; ++t)
        centroid[t] = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))).transpose() / 3.0;
    std::vector<int> order(m);
    std::iota(order.begin(), order.end(), 0);

    // Splits are done from an explicit work list, so no recursion depth issue on big meshes.
    // The children of a node are (first, first + 1), left children at odd indices.
    struct BuildNode {
        Vec3 lo, hi;
        int first, count;
    };
    struct Keyed {
        double key;
        int index;
    };
    std::vector<Keyed> keyed(m);
    std::vector<BuildNode> build;
    build.reserve(2 * (m / kLeafSize + 1));
    build.push_back({Vec3::Zero(), Vec3::Zero(), 0, static_cast<int>(m)});
    std::vector<int> todo{0};
    while (!todo.empty()) {
        const int ni = todo.back();
        todo.pop_back();
        const int first = build[ni].first, count = build[ni].count;
        Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        if (count <= kLeafSize) {  // a leaf; the boxes of inner nodes are their children's union (below)
            for (int s = first; s < first + count; ++s)
                for (int k = 0; k < 3; ++k) {
                    const Vec3 p = V.row(F(order[s], k));
                    lo = lo.cwiseMin(p);
                    hi = hi.cwiseMax(p);
                }
            build[ni].lo = lo;
            build[ni].hi = hi;
            continue;
        }
        Vec3 clo = lo, chi = hi;
        for (int s = first; s < first + count; ++s) {
            clo = clo.cwiseMin(centroid[order[s]]);
            chi = chi.cwiseMax(centroid[order[s]]);
        }
        // The longest axis of the centroids' box separates them best.
        int axis = 0;
        (chi - clo).maxCoeff(&axis);
        int mid = first + count / 2;
        // The same comparisons as on the indices with their centroids looked up, so the same
        // order, but on keys side by side.
        for (int s = first; s < first + count; ++s) keyed[s] = {centroid[order[s]][axis], order[s]};
        bool median = split == Split::Median;
        if (!median) {  // one pass: the centroids below the middle of their box go left
            const double middle = 0.5 * (clo[axis] + chi[axis]);
            mid = static_cast<int>(std::partition(keyed.begin() + first, keyed.begin() + first + count,
                                                  [&](const Keyed& x) { return x.key < middle; }) -
                                   keyed.begin());
            median = std::min(mid - first, first + count - mid) < count / kMinSideFraction;
            if (median) mid = first + count / 2;
        }
        if (median)
            std::nth_element(keyed.begin() + first, keyed.begin() + mid, keyed.begin() + first + count,
                             [](const Keyed& x, const Keyed& y) { return x.key < y.key; });
        for (int s = first; s < first + count; ++s) order[s] = keyed[s].index;
        const int left = static_cast<int>(build.size());
        build.push_back({Vec3::Zero(), Vec3::Zero(), first, mid - first});
        build.push_back({Vec3::Zero(), Vec3::Zero(), mid, first + count - mid});
        build[ni].first = left;
        build[ni].count = 0;
        todo.push_back(left);
        todo.push_back(left + 1);
    }
    // Children come after their parent, so a backward pass has them ready (min and max are exact:
    // the same boxes as from the triangles).
    for (size_t i = build.size(); i-- > 0;)
        if (build[i].count == 0) {
            const BuildNode &l = build[build[i].first], &r = build[build[i].first + 1];
            build[i].lo = l.lo.cwiseMin(r.lo);
            build[i].hi = l.hi.cwiseMax(r.hi);
        }
    // A build node's (first, count) as Children stores it: an inner node's pair index.
    auto link = [](const BuildNode& b, int& first, int& count) {
        first = b.count > 0 ? b.first : (b.first - 1) / 2;
        count = b.count;
    };
    for (int k = 0; k < 3; ++k) {
        root_lo_[k] = float_below(build[0].lo[k]);
        root_hi_[k] = float_above(build[0].hi[k]);
    }
    link(build[0], root_first_, root_count_);
    children_.resize(build.size() / 2);
    for (size_t i = 1; i < build.size(); ++i) {
        Children& c = children_[(i - 1) / 2];
        const int side = static_cast<int>((i - 1) % 2);
        for (int k = 0; k < 3; ++k) {
            c.lo[k][side] = float_below(build[i].lo[k]);
            c.hi[k][side] = float_above(build[i].hi[k]);
        }
        link(build[i], c.first[side], c.count[side]);
    }
    // Freed before the corners are copied: the build's peak memory is then about the tree's own.
    std::vector<BuildNode>().swap(build);
    std::vector<Vec3>().swap(centroid);
    std::vector<Keyed>().swap(keyed);

    corners_.reserve(3 * m);
    face_.reserve(m);
    slot_.resize(m);
    box_.resize(m);
    for (int t : order) {
        Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        for (int k = 0; k < 3; ++k) {
            const Vec3 p = V.row(F(t, k));
            corners_.push_back(p);
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        TriangleBox& box = box_[face_.size()];
        for (int k = 0; k < 3; ++k) {
            box.lo[k] = float_below(lo[k]);
            box.hi[k] = float_above(hi[k]);
        }
        slot_[t] = static_cast<int>(face_.size());
        face_.push_back(t);
    }
}

int AabbTree::last_slot() const {
    const LastAnswer& last = last_answers[id_ % kLastAnswers];
    return last.tree == id_ && last.slot < face_count() ? last.slot : -1;
}

void AabbTree::remember(int slot) const { last_answers[id_ % kLastAnswers] = {id_, slot}; }

ClosestPoint AabbTree::on_slot(const Vec3& q, int slot) const {
    ClosestPoint r;
    r.point = closest_on_triangle(q, corners_[3 * slot], corners_[3 * slot + 1], corners_[3 * slot + 2], r.bary);
    r.face = face_[slot];
    r.sq_distance = (r.point - q).squaredNorm();
    return r;
}

template <class BoxKey, class Leaf>
void AabbTree::traverse(const double& bound, double root_key, BoxKey&& box_key, Leaf&& leaf) const {
    struct Entry {
        int first, count;  // as Children::first and count
        double key;
    };
    Entry stack[kStackSize];
    int top = 0;
    Entry e{root_first_, root_count_, root_key};
    if (e.key > bound) return;
    for (;;) {
        if (e.count == 0) {
            const Children& c = children_[e.first];
            double k[2];
            box_key(c, k[0], k[1]);
            // Into the nearer child at once (the first on a tie), the other one kept for later;
            // branch free, as which child is nearer is hard to predict.
            const int near = k[1] < k[0], far = 1 - near;
            stack[top] = {c.first[far], c.count[far], k[far]};
            top += k[far] <= bound;
            if (k[near] <= bound) {
                e = {c.first[near], c.count[near], k[near]};
                continue;
            }
        } else {
            for (int s = e.first; s < e.first + e.count; ++s)
                if (leaf(s)) return;
        }
        do {  // the next kept node still within the bound, which may have shrunk since
            if (top == 0) return;
            e = stack[--top];
        } while (e.key > bound);
    }
}

template <class Leaf>
void AabbTree::visit(const Vec3& q, const double& bound, Leaf&& leaf) const {
    traverse(
        bound, box_sq_distance(q, root_lo_, root_hi_),
        [&](const Children& c, double& k0, double& k1) { sibling_sq_distances(q, c, k0, k1); },
        [&](int s) {
            return triangle_box_sq_distance(q, box_[s]) <= bound &&
                   leaf(s, corners_[3 * s], corners_[3 * s + 1], corners_[3 * s + 2]);
        });
}

ClosestPoint AabbTree::search(const Vec3& q, ClosestPoint best) const {
    // Nothing is nearer than a triangle at distance 0 (a query on the mesh, e.g. a point
    // projected before): the search would only confirm it.
    if (best.face >= 0 && best.sq_distance == 0) return best;
    visit(q, best.sq_distance, [&](int s, const Vec3& a, const Vec3& b, const Vec3& c) {
        Vec3 bary;
        const Vec3 p = closest_on_triangle(q, a, b, c, bary);
        const double d = (p - q).squaredNorm();
        // `<=` only until the first hit, so that a hint equal to the distance still finds it.
        if (d < best.sq_distance || (best.face < 0 && d <= best.sq_distance)) {
            best.point = p;
            best.face = face_[s];
            best.sq_distance = d;
            best.bary = bary;
        }
        return best.sq_distance == 0 && best.face >= 0;  // as above
    });
    return best;
}

int AabbTree::within_face(const Vec3& q, double sq_distance) const {
    // The same test on the last answer's triangle first: a yes there is the search's yes.
    auto near = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        Vec3 bary;
        return (closest_on_triangle(q, a, b, c, bary) - q).squaredNorm() <= sq_distance;
    };
    const int last = last_slot();
    if (last >= 0 && near(corners_[3 * last], corners_[3 * last + 1], corners_[3 * last + 2])) return face_[last];
    int found = -1;
    visit(q, sq_distance, [&](int s, const Vec3& a, const Vec3& b, const Vec3& c) {
        if (!near(a, b, c)) return false;
        found = s;
        return true;
    });
    if (found < 0) return -1;
    remember(found);
    return face_[found];
}

RayHit AabbTree::ray_cast(const Vec3& origin, const Vec3& direction, double t_max) const {
    if (!origin.allFinite()) throw std::invalid_argument("ray_cast: the origin is not finite");
    if (!direction.allFinite()) throw std::invalid_argument("ray_cast: the direction is not finite");
    if (direction.isZero(0)) throw std::invalid_argument("ray_cast: the direction is zero");
    if (!(t_max >= 0)) throw std::invalid_argument("ray_cast: t_max must be 0 or more");
    Vec3 inv;
    for (int k = 0; k < 3; ++k) inv[k] = direction[k] != 0 ? 1 / direction[k] : 0;
    RayHit best;
    best.t = t_max;
    traverse(
        best.t, ray_box_entry(origin, direction, inv, root_lo_, root_hi_, best.t),
        [&](const Children& c, double& k0, double& k1) {
            float lo[3], hi[3];
            child_box(c, 0, lo, hi);
            k0 = ray_box_entry(origin, direction, inv, lo, hi, best.t);
            child_box(c, 1, lo, hi);
            k1 = ray_box_entry(origin, direction, inv, lo, hi, best.t);
        },
        [&](int s) {
            double t;
            Vec3 bary;
            if (ray_triangle(origin, direction, corners_[3 * s], corners_[3 * s + 1], corners_[3 * s + 2], t, bary) &&
                (t < best.t || (best.face < 0 && t <= best.t))) {
                best.face = face_[s];
                best.t = t;
                best.bary = bary;
            }
            return false;
        });
    if (best.face < 0) best.t = std::numeric_limits<double>::infinity();
    return best;
}

ClosestPoint AabbTree::closest_point(const Vec3& q) const {
    return closest_point(q, std::numeric_limits<double>::infinity());
}

ClosestPoint AabbTree::closest_point(const Vec3& q, double hint_sq_distance) const {
    // A search bounded by a value at least the nearest distance finds what the unbounded one
    // finds, ties included: the hint, else the distance to the last answer's triangle (one of
    // the distances the search compares), else none.
    const double none = std::numeric_limits<double>::infinity();
    const int last = last_slot();
    const double last_sq = last >= 0 ? on_slot(q, last).sq_distance : none;
    ClosestPoint best;
    best.face = -1;
    for (const double bound : {hint_sq_distance < last_sq ? hint_sq_distance : -1.0, last_sq, none}) {
        if (!(bound >= 0)) continue;  // no hint, or one looser than the last answer's
        best.sq_distance = bound;
        best = search(q, best);
        if (best.face >= 0) {
            remember(slot_[best.face]);
            break;
        }
    }
    return best;
}

ClosestPoint AabbTree::closest_point_near(const Vec3& q, int hint_face) const {
    if (hint_face < 0 || hint_face >= face_count()) return closest_point(q);
    const ClosestPoint best = search(q, on_slot(q, slot_[hint_face]));
    remember(slot_[best.face]);  // the hint's face at worst
    return best;
}

}  // namespace lwr
