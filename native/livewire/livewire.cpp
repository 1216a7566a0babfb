#include "livewire/livewire.h"

#include "mesh/parallel.h"
#include "mesh/validate.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define LWR_LIVEWIRE_SSE2 1
#endif

#if defined(__GNUC__) || defined(__clang__)
#define LWR_LAMBDA_INLINE __attribute__((always_inline))
#else
#define LWR_LAMBDA_INLINE
#endif

namespace lwr {

namespace {

constexpr int kMaxSteinerPoints = 16;
constexpr float kUnreached = std::numeric_limits<float>::infinity();
// Queue pops per step of a seed's search between two looks of path_to() (about 0.2 ms).
constexpr size_t kSeedChunk = 1024;

// A cache-friendly vertex order: by the Morton code of the position (21 bits per axis in the
// bounding box), so that vertices close on the surface are close in memory and the search's
// loads per neighbour (distance, edge record, vertex site) hit nearby lines; subdivided meshes
// append their new vertices at the end, which scatters every neighbourhood over the arrays.
// Returns the caller's vertex of each new index.
std::vector<int> spatial_order(const SurfaceMesh& mesh) {
    const int n = mesh.vertices_size();
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
    for (int v = 0; v < n; ++v) {
        lo = lo.cwiseMin(mesh.position(v));
        hi = hi.cwiseMax(mesh.position(v));
    }
    const double cells = double((1 << 21) - 1);
    // A flat axis (zero extent) gets scale 0: 1 / extent would be infinite, and 0 * inf is NaN.
    Vec3 scale;
    for (int k = 0; k < 3; ++k) scale[k] = hi[k] > lo[k] ? cells / (hi[k] - lo[k]) : 0.0;
    auto spread = [](uint64_t x) {  // bit i of x to bit 3 i
        x &= 0x1fffff;
        x = (x | x << 32) & 0x1f00000000ffffULL;
        x = (x | x << 16) & 0x1f0000ff0000ffULL;
        x = (x | x << 8) & 0x100f00f00f00f00fULL;
        x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
        x = (x | x << 2) & 0x1249249249249249ULL;
        return x;
    };
    std::vector<std::pair<uint64_t, int>> keyed(n);
    for (int v = 0; v < n; ++v) {
        // Clamped: the cast of a value outside [0, cells] (or NaN) would be undefined.
        const Vec3 q = (mesh.position(v) - lo).cwiseProduct(scale).cwiseMax(0.0).cwiseMin(cells);
        keyed[v] = {spread(uint64_t(q.x())) | spread(uint64_t(q.y())) << 1 | spread(uint64_t(q.z())) << 2, v};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = keyed[i].second;
    return order;
}

// The mesh renumbered: vertex i is order[i] of `mesh`, faces sorted by their smallest new vertex
// (SurfaceMesh numbers edges in face order, so edges follow the vertices too).
SurfaceMesh renumbered(const SurfaceMesh& mesh, const std::vector<int>& order) {
    const int n = mesh.vertices_size();
    std::vector<int> index(n);
    Points V(n, 3);
    for (int i = 0; i < n; ++i) {
        index[order[i]] = i;
        V.row(i) = mesh.position(order[i]).transpose();
    }
    std::vector<std::pair<int, std::array<int, 3>>> faces;
    faces.reserve(mesh.faces_size());
    for (int f = 0; f < mesh.faces_size(); ++f) {
        const auto fv = mesh.face_vertices(f);
        const std::array<int, 3> c = {index[fv[0]], index[fv[1]], index[fv[2]]};
        faces.push_back({std::min({c[0], c[1], c[2]}), c});
    }
    std::stable_sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Faces F(faces.size(), 3);
    for (size_t f = 0; f < faces.size(); ++f)
        for (int i = 0; i < 3; ++i) F(f, i) = faces[f].second[i];
    return SurfaceMesh::from_arrays(V, F);
}

// Mesh vertices plus k points inside every edge (at t = (j + 1) / (k + 1) from the edge's smaller
// vertex), with arcs between every two nodes on the boundary of a face that do not lie on one
// edge, and between consecutive nodes along each edge. Implicit: node v is vertex v, node
// n_vertices + k e + j is point j of edge e, and the arcs of a node are enumerated from the mesh
// around it: nothing per node or per arc is stored (1M faces have 40M arcs), only a record per edge.
// The graph numbers the vertices and edges of its own copy of the mesh in spatial_order;
// vertex_of/node_of_vertex and curve_point translate to the caller's indices.
class SteinerGraph {
public:
    SteinerGraph() = default;
    SteinerGraph(const SurfaceMesh& caller_mesh, int k)
        : vertex_of_(spatial_order(caller_mesh)),
          mesh_(renumbered(caller_mesh, vertex_of_)),
          k_(k),
          n_vertices_(mesh_.vertices_size()) {
        const SurfaceMesh& mesh = mesh_;
        node_of_.resize(n_vertices_);
        for (int i = 0; i < n_vertices_; ++i) node_of_[vertex_of_[i]] = i;
        for (int j = 0; j < k; ++j) {
            t_[j] = double(j + 1) / (k + 1);
            t_float_[j] = static_cast<float>(t_[j]);
        }
        edges_.resize(mesh.edges_size());
        for (int e = 0; e < mesh.edges_size(); ++e) {
            EdgeRecord& r = edges_[e];
            int h = SurfaceMesh::halfedge_of_edge(e, 0);
            if (mesh.to_vertex(h) < mesh.from_vertex(h)) h = SurfaceMesh::opposite(h);
            r.v0 = mesh.from_vertex(h);
            r.v1 = mesh.to_vertex(h);
            for (int i = 0; i < 2; ++i, h = SurfaceMesh::opposite(h)) {
                r.corner[i] = r.to_v0[i] = r.to_v1[i] = -1;
                if (mesh.is_border_halfedge(h)) continue;
                // h runs v0 -> v1 (i = 0) or v1 -> v0 (i = 1); next(h) leaves its end for the corner.
                const int hn = mesh.next(h), hp = mesh.next(hn);
                r.corner[i] = mesh.to_vertex(hn);
                r.to_v1[i] = SurfaceMesh::edge(i == 0 ? hn : hp);
                r.to_v0[i] = SurfaceMesh::edge(i == 0 ? hp : hn);
            }
        }
        measure_arcs();
    }

    int size() const { return n_vertices_ + k_ * mesh_.edges_size(); }
    //! Euclidean lengths of the shortest arc (a lower bound: the closest two nodes on a face's
    //! boundary) and of the longest (the longest edge).
    double shortest_arc() const { return shortest_arc_; }
    double longest_arc() const { return longest_arc_; }
    const SurfaceMesh& mesh() const { return mesh_; }
    //! The caller's vertex of graph vertex i, and the graph node of the caller's vertex v.
    int vertex_of(int i) const { return vertex_of_[i]; }
    int node_of_vertex(int v) const { return node_of_[v]; }
    bool is_vertex(int node) const { return node < n_vertices_; }
    int first_point(int e) const { return n_vertices_ + k_ * e; }
    //! Edge and index along it of a node that is not a vertex.
    std::pair<int, int> point_of(int node) const {
        const int i = node - n_vertices_, e = i / k_;
        return {e, i - e * k_};
    }
    //! Parameter of point j from the edge's smaller vertex.
    double t(int j) const { return t_[j]; }
    //! The same in float, padded with zeros: four can be read from any j < k.
    const float* t_float() const { return t_float_.data(); }
    std::pair<int, int> edge_vertices(int e) const { return {edges_[e].v0, edges_[e].v1}; }
    static Vec3 point_position(const Vec3& p0, const Vec3& p1, double t) { return (1 - t) * p0 + t * p1; }

    //! The node as a point of the caller's mesh (its vertex indices; t from the smaller one).
    CurvePoint curve_point(int node) const {
        CurvePoint p;
        if (is_vertex(node)) {
            p.vertex = vertex_of_[node];
            p.position = mesh_.position(node);
            return p;
        }
        const auto [e, j] = point_of(node);
        const auto [v0, v1] = edge_vertices(e);
        p.edge_v0 = vertex_of_[v0];
        p.edge_v1 = vertex_of_[v1];
        p.t = t(j);
        if (p.edge_v0 > p.edge_v1) {  // point j from v0 is point k - 1 - j from v1
            std::swap(p.edge_v0, p.edge_v1);
            p.t = t(k_ - 1 - j);
        }
        p.position = point_position(mesh_.position(node_of_[p.edge_v0]), mesh_.position(node_of_[p.edge_v1]), p.t);
        return p;
    }

    //! Calls on_vertex(w) for every neighbour of vertex v that is a mesh vertex, and
    //! on_points(e, j0, j1, v0, v1) for its neighbours that are points j0 <= j < j1 of edge
    //! e = (v0, v1), v0 < v1.
    template <class OnVertex, class OnPoints>
    void for_each_neighbor_of_vertex(int v, OnVertex&& on_vertex, OnPoints&& on_points) const {
        const SurfaceMesh& m = mesh_;
        m.for_each_outgoing(v, [&](int h) {
            const int w = m.to_vertex(h), e = SurfaceMesh::edge(h);
            if (k_ == 0)
                on_vertex(w);
            else
                on_points(e, v < w ? 0 : k_ - 1, v < w ? 1 : k_, edges_[e].v0, edges_[e].v1);
            if (!m.is_border_halfedge(h)) {
                const int across = SurfaceMesh::edge(m.next(h));
                on_points(across, 0, k_, edges_[across].v0, edges_[across].v1);
            }
        });
    }
    //! The same for point j of edge e.
    template <class OnVertex, class OnPoints>
    void for_each_neighbor_of_point(int e, int j, OnVertex&& on_vertex, OnPoints&& on_points) const {
        const EdgeRecord& r = edges_[e];
        if (j == 0)
            on_vertex(r.v0);
        else
            on_points(e, j - 1, j, r.v0, r.v1);
        if (j == k_ - 1)
            on_vertex(r.v1);
        else
            on_points(e, j + 1, j + 2, r.v0, r.v1);
        for (int i = 0; i < 2; ++i) {
            const int c = r.corner[i];
            if (c < 0) continue;
            on_vertex(c);
            on_points(r.to_v0[i], 0, k_, std::min(c, r.v0), std::max(c, r.v0));
            on_points(r.to_v1[i], 0, k_, std::min(c, r.v1), std::max(c, r.v1));
        }
    }

private:
    std::vector<int> vertex_of_, node_of_;
    SurfaceMesh mesh_;
    int k_ = 0, n_vertices_ = 0;
    std::array<double, kMaxSteinerPoints> t_{};
    std::array<float, kMaxSteinerPoints + 3> t_float_{};
    // Per edge: vertices v0 < v1, and per side (face of the halfedge v0 -> v1, then of v1 -> v0)
    // the opposite corner and the face's edges from it to v0 and to v1 (-1 on a border), so that
    // a point's neighbours come from one record instead of a walk through the halfedges.
    struct EdgeRecord {
        int v0, v1;
        int corner[2], to_v0[2], to_v1[2];
    };
    std::vector<EdgeRecord> edges_;
    double shortest_arc_ = 0, longest_arc_ = 0;

    void measure_arcs() {
        shortest_arc_ = std::numeric_limits<double>::infinity();
        longest_arc_ = 0;
        std::vector<Vec3> nodes;
        for (int f = 0; f < mesh_.faces_size(); ++f) {
            const auto fv = mesh_.face_vertices(f);
            nodes.clear();
            for (int i = 0; i < 3; ++i) {
                const Vec3 &p = mesh_.position(fv[i]), &q = mesh_.position(fv[(i + 1) % 3]);
                nodes.push_back(p);
                for (int j = 0; j < k_; ++j) nodes.push_back(point_position(p, q, t_[j]));
                longest_arc_ = std::max(longest_arc_, (q - p).norm());
            }
            for (size_t a = 0; a < nodes.size(); ++a)
                for (size_t b = a + 1; b < nodes.size(); ++b)
                    shortest_arc_ = std::min(shortest_arc_, (nodes[b] - nodes[a]).squaredNorm());
        }
        shortest_arc_ = std::sqrt(shortest_arc_);
    }
};

// What the search reads of a mesh vertex under one metric field: position and tensor (float:
// distances are float anyway).
struct VertexSite {
    Vec3 p;
    Eigen::Vector3f a;
};

// A node as the cost sees it: position, and the tensors it interpolates between at t.
struct NodeSite {
    Vec3 p;
    Eigen::Vector3f a0, a1;
    float t;
};

NodeSite vertex_node_site(const VertexSite& s) { return {s.p, s.a, s.a, 0.0f}; }
NodeSite point_node_site(const VertexSite& s0, const VertexSite& s1, double t) {
    return {SteinerGraph::point_position(s0.p, s1.p, t), s0.a, s1.a, static_cast<float>(t)};
}

// The cost of the step e from node a to the node interpolating b0, b1 at t: step_cost of
// metric.h in float. Symmetric: from b to a, e only flips sign.
float arc_cost(const NodeSite& a, const Eigen::Vector3f& b0, const Eigen::Vector3f& b1, float t,
               const Eigen::Vector3f& e) {
    return step_cost_of_squared_norms(interpolated_squared_norm(a.a0, a.a1, a.t, e),
                                      interpolated_squared_norm(b0, b1, t, e));
}

// Queue of nodes keyed by non-negative float distance, in buckets of keys [i w, (i + 1) w) (Dial;
// Dinitz 1978): with w at most the cheapest arc, any node of the first non-empty bucket is final,
// so the nodes of a bucket leave in any order, each push and pop O(1), instead of the
// O(log) moves of a heap. With a wider w (forced on meshes whose arcs span many magnitudes) the
// search stays exact but is label-correcting: a node may be reached cheaper after it left and is
// then queued again (first in, first out within the bucket, as in Bellman-Ford, so each bucket
// costs polynomial work). Keys pushed must not be below the current bucket; a node whose
// distance drops is pushed again and the caller skips its stale entries. The buckets form a
// ring: a key pushed while bucket i is processed is below (i + 1) w + the longest arc, so a ring
// of longest arc / w + 2 buckets keeps them apart; a ring that small is reused all along, so
// its memory is that of the front, not of every key ever queued. At most kQueueBuckets:
// w >= longest arc / (kQueueBuckets - 2).
constexpr int kQueueBuckets = 1 << 14;

class BucketQueue {
public:
    //! Empties the queue for keys from 0 in buckets of width w > 0, for arcs no longer than
    //! `longest` <= w (kQueueBuckets - 2).
    void reset(double w, double longest) {
        size_t ring = 1;  // a power of two
        while (ring < kQueueBuckets && ring < longest / w + 2) ring *= 2;
        used_ = std::max(used_, ring);  // buckets a previous search may have left entries in
        for (size_t i = 0; i < used_; ++i) buckets_[i].clear();
        mask_ = static_cast<int64_t>(ring) - 1;
        inverse_width_ = 1 / w;
        width_ = w;
        current_ = 0;
        cursor_ = 0;
        size_ = 0;
    }
    bool empty() const { return size_ == 0; }
    //! Every key still queued is at least this.
    double floor() const { return double(current_) * width_; }
    void push(float key, int node) {
        const int64_t i = std::max(current_, static_cast<int64_t>(double(key) * inverse_width_));
        buckets_[i & mask_].push_back({key, node});
        ++size_;
    }
    //! Demands !empty(). `dist` is the caller's distance per node: on entering a bucket its
    //! entries whose key is no longer their node's distance (stale: the node was pushed again,
    //! lower) are dropped in one branch-free pass, since in the search's loop that test would be
    //! a mispredicted branch for most of them (two thirds of the entries are stale). Entries
    //! pushed into the bucket after that (label-correcting) are left for the caller to test.
    //! Node -1 when only stale entries were left (the queue is empty then).
    std::pair<float, int> pop(const float* dist) {
        for (;;) {
            std::vector<Entry>& b = buckets_[current_ & mask_];
            if (cursor_ < b.size()) {
                --size_;
                const Entry top = b[cursor_++];
                return {top.key, top.node};
            }
            b.clear();
            cursor_ = 0;
            ++current_;
            std::vector<Entry>& next = buckets_[current_ & mask_];
            size_t live = 0;
            for (const Entry& x : next) {
                next[live] = x;
                live += x.key == dist[x.node];
            }
            size_ -= next.size() - live;
            next.resize(live);
            if (size_ == 0) return {0.0f, -1};
        }
    }

private:
    struct Entry {
        float key;
        int node;
    };
    std::array<std::vector<Entry>, kQueueBuckets> buckets_;  // the first ring = mask_ + 1 in use
    size_t used_ = 0;
    int64_t mask_ = 0;
    double width_ = 1, inverse_width_ = 1;
    int64_t current_ = 0;
    size_t cursor_ = 0, size_ = 0;
};

// What a search reads of one metric field: the sites in the graph's vertex order, and the width
// of its queue's buckets.
struct SearchField {
    std::vector<VertexSite> sites;
    double bucket_width = 1;
};

// The field is in the caller's vertex order. A step e costs at least |e| sqrt(min_v (1 - |a_v|^2))
// (metric.h: e^T M e >= |e|^2 (1 - max |a|^2)), so the cheapest arc costs at least that times the
// shortest arc; 0.99 of it absorbs the float rounding of the costs.
SearchField search_field(const SteinerGraph& g, const MetricField& field) {
    const SurfaceMesh& mesh = g.mesh();
    SearchField f;
    f.sites.resize(mesh.vertices_size());
    double least_weight = 1;
    for (int i = 0; i < mesh.vertices_size(); ++i) {
        VertexSite& s = f.sites[i];
        s.p = mesh.position(i);
        s.a = field.isotropic() ? Eigen::Vector3f::Zero() : Eigen::Vector3f(field.a[g.vertex_of(i)].cast<float>());
        if (!mesh.is_isolated(i)) least_weight = std::min(least_weight, 1 - s.a.cast<double>().squaredNorm());
    }
    const double exact = 0.99 * g.shortest_arc() * std::sqrt(std::max(0.0, least_weight));
    f.bucket_width = std::max(exact, g.longest_arc() / (kQueueBuckets - 2));
    if (!(f.bucket_width > 1e-200)) f.bucket_width = 1;  // arcs of rounding size: one bucket
    return f;
}

// Distances (float: half the memory traffic, ample precision for choosing paths) and
// shortest-path predecessors from one source, apart: most accesses only read a distance.
struct Search {
    std::vector<float> dist;
    std::vector<int> pred;
    BucketQueue queue;  // kept with the search so that repeated searches reuse its memory
    //! Every node closer than this is final (its distance and predecessor change no more).
    float final_below = 0;
};

// The largest float not above x >= 0.
float float_below(double x) {
    const float f = static_cast<float>(x);
    return double(f) > x ? std::nextafter(f, 0.0f) : f;
}

// Unreached entries past the last node, so that four distances can be read from any node.
constexpr int kDistancePadding = 3;

#if LWR_LIVEWIRE_SSE2
// x0 + (x1 + x2), the order of Eigen's dot() and squaredNorm() of a Vector3f, four lanes at once.
inline __m128 dot3(__m128 x0, __m128 y0, __m128 x1, __m128 y1, __m128 x2, __m128 y2) {
    return _mm_add_ps(_mm_mul_ps(x0, y0), _mm_add_ps(_mm_mul_ps(x1, y1), _mm_mul_ps(x2, y2)));
}
inline __m128 splat(float x) { return _mm_set1_ps(x); }
// interpolated_squared_norm() of metric.h for four steps (ex, ey, ez) with squared norms sq, at
// the site between a0 and a1 at t (per lane): the same operations in the same order.
inline __m128 interpolated_squared_norm4(const Eigen::Vector3f& a0, const Eigen::Vector3f& a1, __m128 t, __m128 ex,
                                         __m128 ey, __m128 ez, __m128 sq) {
    const __m128 p0 = dot3(splat(a0.x()), ex, splat(a0.y()), ey, splat(a0.z()), ez);
    const __m128 p1 = dot3(splat(a1.x()), ex, splat(a1.y()), ey, splat(a1.z()), ez);
    const __m128 w0 = _mm_mul_ps(_mm_mul_ps(_mm_sub_ps(splat(1.0f), t), p0), p0);
    return _mm_sub_ps(_mm_sub_ps(sq, w0), _mm_mul_ps(_mm_mul_ps(t, p1), p1));
}
#endif

// Starts a search from `source`: Dijkstra with a bucket queue, run by advance().
void start(const SteinerGraph& g, const SearchField& field, int source, Search& s) {
    s.dist.assign(g.size() + kDistancePadding, kUnreached);
    s.pred.assign(g.size(), -1);
    s.queue.reset(field.bucket_width, g.longest_arc());
    s.dist[source] = 0;
    s.queue.push(0.0f, source);
    s.final_below = 0;
}

// Pops up to `pops` entries; stops early once `stop_at` is final (-1: never) or the queue is
// empty. Sets final_below (infinite once the queue is empty); true when the search is over.
#if defined(__GNUC__)
__attribute__((noinline, noclone))  // one copy (GCC's clones per caller kept a neighbour call apart, +8 %)
#endif
bool advance(const SteinerGraph& g, const SearchField& field, int stop_at, size_t pops, Search& s) {
    float* const dist = s.dist.data();
    int* const pred = s.pred.data();
    const VertexSite* const sites = field.sites.data();
    BucketQueue& queue = s.queue;
    for (; pops > 0 && !queue.empty(); --pops) {
        // Named copies, not a structured binding: lambdas below capture them (C++17).
        const auto top = queue.pop(dist);
        const float d = top.first;
        const int u = top.second;
        if (u < 0) break;            // only stale entries were left
        if (d != dist[u]) continue;  // stale: pushed into its bucket after pop() entered it
        if (stop_at >= 0 && queue.floor() > dist[stop_at]) {
            s.final_below = float_below(queue.floor());
            return true;  // nothing queued can improve it
        }
        NodeSite su;
        auto relax = [&](int v, float cost) {
            const float nd = d + cost;
            if (nd < dist[v]) {
                dist[v] = nd;
                pred[v] = u;
                queue.push(nd, v);
            }
        };
        // A neighbour at distance <= d cannot improve (costs are >= 0): skip it before paying
        // for its cost. That is every settled neighbour.
        auto on_vertex = [&](int w) {
            if (dist[w] <= d) return;
            const VertexSite& sw = sites[w];
            relax(w, arc_cost(su, sw.a, sw.a, 0.0f, (sw.p - su.p).cast<float>()));
        };
        // The steps to the points of one edge, p0 + t (p1 - p0) - su.p, from two vectors. Inline:
        // a call per edge (six to eight per pop) cost more than the registers it frees.
        auto on_points = [&](int e, int j0, int j1, int v0, int v1) LWR_LAMBDA_INLINE {
            const int first = g.first_point(e);
            const VertexSite &s0 = sites[v0], &s1 = sites[v1];
#if LWR_LIVEWIRE_SSE2
            // Four points at a time, settled or not: arc_cost's arithmetic in four lanes costs
            // less than its scalar form for the two or three unsettled points an edge has on
            // average. A settled point's distance is <= d <= d + cost, so it is not relaxed.
            for (int j = j0; j1 - j0 > 1 && j < j1; j += 4) {
                // Nothing to pay for when every point is settled (distance <= d).
                const __m128 known = _mm_loadu_ps(dist + first + j);
                const int lanes_in = (1 << std::min(4, j1 - j)) - 1;
                if (!(_mm_movemask_ps(_mm_cmpgt_ps(known, splat(d))) & lanes_in)) continue;
                const Eigen::Vector3f base = (s0.p - su.p).cast<float>(), along = (s1.p - s0.p).cast<float>();
                const __m128 t = _mm_loadu_ps(g.t_float() + j);
                const __m128 ex = _mm_add_ps(splat(base.x()), _mm_mul_ps(t, splat(along.x())));
                const __m128 ey = _mm_add_ps(splat(base.y()), _mm_mul_ps(t, splat(along.y())));
                const __m128 ez = _mm_add_ps(splat(base.z()), _mm_mul_ps(t, splat(along.z())));
                const __m128 sq = dot3(ex, ex, ey, ey, ez, ez);
                const __m128 qa = interpolated_squared_norm4(su.a0, su.a1, splat(su.t), ex, ey, ez, sq);
                const __m128 qb = interpolated_squared_norm4(s0.a, s1.a, t, ex, ey, ez, sq);
                const __m128 zero = _mm_setzero_ps();
                const __m128 cost = _mm_mul_ps(
                    splat(0.5f), _mm_add_ps(_mm_sqrt_ps(_mm_max_ps(qa, zero)), _mm_sqrt_ps(_mm_max_ps(qb, zero))));
                const __m128 nd = _mm_add_ps(splat(d), cost);
                int lower = _mm_movemask_ps(_mm_cmplt_ps(nd, known)) & lanes_in;
                if (!lower) continue;
                alignas(16) float lanes[4];
                _mm_store_ps(lanes, nd);
                for (int i = 0; i < 4; ++i) {
                    if (!(lower >> i & 1)) continue;
                    const int v = first + j + i;
                    dist[v] = lanes[i];
                    pred[v] = u;
                    queue.push(lanes[i], v);
                }
            }
            if (j1 - j0 > 1) return;
#endif
            const Eigen::Vector3f base = (s0.p - su.p).cast<float>(), along = (s1.p - s0.p).cast<float>();
            for (int j = j0; j < j1; ++j)
                if (dist[first + j] > d) {
                    const float t = g.t(j);
                    relax(first + j, arc_cost(su, s0.a, s1.a, t, base + t * along));
                }
        };
        if (g.is_vertex(u)) {
            su = vertex_node_site(sites[u]);
            g.for_each_neighbor_of_vertex(u, on_vertex, on_points);
        } else {
            const auto [e, j] = g.point_of(u);
            const auto [v0, v1] = g.edge_vertices(e);
            su = point_node_site(sites[v0], sites[v1], g.t(j));
            g.for_each_neighbor_of_point(e, j, on_vertex, on_points);
        }
    }
    // Below the current bucket every node left the queue, and keys pushed from now on are at
    // least the bucket's floor, so no distance below it changes any more.
    s.final_below = queue.empty() ? kUnreached : float_below(queue.floor());
    return queue.empty();
}

// Runs one search per field to completion or until stop_at is final (in parallel when there
// are two).
void propagate_all(const SteinerGraph& g, const std::vector<SearchField>& fields, int source, int stop_at,
                   std::vector<Search>& searches) {
    searches.resize(fields.size());
    parallel_for(
        static_cast<int>(fields.size()),
        [&](int i) {
            start(g, fields[i], source, searches[i]);
            advance(g, fields[i], stop_at, std::numeric_limits<size_t>::max(), searches[i]);
        },
        1);
}

// The node path source -> w of the search with the least distance to w (the first of equal
// ones; w reachable in at least one of them).
std::vector<int> node_path(const Search& best, int w) {
    std::vector<int> path;
    const size_t bound = best.pred.size();
    for (int u = w; u != -1 && path.size() <= bound; u = best.pred[u]) path.push_back(u);
    std::reverse(path.begin(), path.end());
    return path;
}

std::vector<int> best_path(const std::vector<Search>& searches, int w) {
    const Search* best = &searches[0];
    for (const Search& s : searches)
        if (s.dist[w] < best->dist[w]) best = &s;
    return node_path(*best, w);
}

// The search best_path would take for w once all are complete, if that is decided already
// (nullptr if not): the least final distance, where every search that is not final at w has
// its floor above it (so its distance will be larger).
const Search* decided_best(const std::vector<const Search*>& searches, int w) {
    const Search* best = nullptr;
    for (const Search* s : searches)
        if (s->dist[w] < s->final_below && (!best || s->dist[w] < best->dist[w])) best = s;
    if (!best) return nullptr;
    for (const Search* s : searches)
        if (!(s->dist[w] < s->final_below) && !(s->final_below > best->dist[w])) return nullptr;
    return best;
}

// alpha and curvature_smoothing are checked where they are used (anisotropic_metric,
// principal_curvatures).
void check_options(const LiveWireOptions& o) {
    if (o.steiner_points < 0 || o.steiner_points > kMaxSteinerPoints)
        throw std::invalid_argument("LiveWire: steiner_points must be in [0, " + std::to_string(kMaxSteinerPoints) +
                                    "], got " + std::to_string(o.steiner_points));
}

}  // namespace

struct LiveWire::Impl {
    SurfaceMesh mesh;
    Curvature curvature;
    std::vector<int> component;
    SteinerGraph graph;
    std::vector<SearchField> fields;  // one per metric field
    // seed() publishes its searches as they go: each is advanced a chunk at a time under its
    // own mutex, and path_to() answers for a vertex as soon as its path is final (the nodes
    // nearest the seed first), waiting on `progressed` for the next chunk otherwise.
    std::mutex seed_mutex;  // one seed() at a time
    std::atomic<int> seed{-1};
    struct SeedSearch {
        Search search;
        int source = -1;  // graph node the search started from
        std::mutex mutex;
    };
    std::vector<std::unique_ptr<SeedSearch>> seeded;  // one per field
    std::mutex progress_mutex;
    std::condition_variable progressed;
    // Readers waiting for the search mutexes: a search lets them in between two chunks (a
    // mutex is not fair, and the search would take it back at once).
    std::atomic<int> readers_waiting{0};

    //! The curve from the seed to w if it is final in the seeded searches, else nothing.
    std::optional<Curve> settled_path(int seed, int w) {
        const int source = graph.node_of_vertex(seed);
        std::vector<std::unique_lock<std::mutex>> locks;
        std::vector<const Search*> searches;
        ++readers_waiting;
        for (const auto& s : seeded) locks.emplace_back(s->mutex);
        --readers_waiting;
        for (const auto& s : seeded) {
            searches.push_back(&s->search);
            if (s->source != source) return std::nullopt;  // not started yet
        }
        const Search* best = decided_best(searches, graph.node_of_vertex(w));
        if (!best) return std::nullopt;
        Curve curve;
        for (int node : node_path(*best, graph.node_of_vertex(w))) curve.points.push_back(graph.curve_point(node));
        curve.control_points.push_back(0);
        if (curve.points.size() > 1) curve.control_points.push_back(static_cast<int>(curve.points.size()) - 1);
        return curve;
    }
    void notify_progress() {
        { const std::lock_guard<std::mutex> waking(progress_mutex); }
        progressed.notify_all();
    }

    void check_vertex(int v, const char* what) const {
        if (v < 0 || v >= mesh.vertices_size())
            throw std::invalid_argument(std::string(what) + " " + std::to_string(v) + " is out of range [0, " +
                                        std::to_string(mesh.vertices_size()) + ")");
        if (mesh.is_isolated(v))
            throw std::invalid_argument(std::string(what) + " " + std::to_string(v) + " lies on no face");
    }
    void check_connected(int a, int b) const {
        if (component[a] != component[b])
            throw std::invalid_argument("control vertices " + std::to_string(a) + " and " + std::to_string(b) +
                                        " lie in different parts of the mesh");
    }
};

LiveWire::LiveWire(const Points& V, const Faces& F, const LiveWireOptions& options) : impl_(new Impl) {
    check_options(options);
    Impl& m = *impl_;
    m.mesh = validated_mesh(V, F, "LiveWire");
    const long long nodes =
        m.mesh.vertices_size() + static_cast<long long>(options.steiner_points) * m.mesh.edges_size();
    if (nodes > std::numeric_limits<int>::max())
        throw std::invalid_argument("LiveWire: " + std::to_string(m.mesh.edges_size()) + " edges with " +
                                    std::to_string(options.steiner_points) +
                                    " Steiner points each are too many graph nodes; use fewer points");
    // The graph does not depend on the metric: build both at once.
    std::vector<MetricField> metrics;
    parallel_for(
        2,
        [&](int part) {
            if (part == 0) {
                m.component = connected_components(m.mesh);
                m.graph = SteinerGraph(m.mesh, options.steiner_points);
            } else if (options.metric == LiveWireOptions::Metric::Anisotropic) {
                m.curvature = principal_curvatures(m.mesh, options.curvature_smoothing);
                for (PrincipalDirection d : {PrincipalDirection::Max, PrincipalDirection::Min})
                    metrics.push_back(anisotropic_metric(m.curvature, d, options.alpha));
            } else {
                metrics.emplace_back();
            }
        },
        1);
    for (const MetricField& f : metrics) {
        m.fields.push_back(search_field(m.graph, f));
        m.seeded.push_back(std::make_unique<Impl::SeedSearch>());
    }
}

LiveWire::~LiveWire() = default;
LiveWire::LiveWire(LiveWire&&) noexcept = default;
LiveWire& LiveWire::operator=(LiveWire&&) noexcept = default;

const SurfaceMesh& LiveWire::mesh() const { return impl_->mesh; }
const Curvature& LiveWire::curvature() const { return impl_->curvature; }
int LiveWire::seed_vertex() const { return impl_->seed; }

Curve LiveWire::trace(const std::vector<int>& control_vertices, bool closed) const {
    const Impl& m = *impl_;
    const int n = static_cast<int>(control_vertices.size());
    if (n < 2) throw std::invalid_argument("trace: need at least two control vertices, got " + std::to_string(n));
    for (int v : control_vertices) m.check_vertex(v, "trace: control vertex");
    const int pieces = closed ? n : n - 1;
    for (int i = 0; i < pieces; ++i) {
        const int a = control_vertices[i], b = control_vertices[(i + 1) % n];
        if (a == b)
            throw std::invalid_argument("trace: consecutive control vertices " + std::to_string(i) + " and " +
                                        std::to_string((i + 1) % n) + " are both vertex " + std::to_string(a));
        m.check_connected(a, b);
    }
    if (closed) {
        std::vector<int> distinct = control_vertices;
        std::sort(distinct.begin(), distinct.end());
        if (std::unique(distinct.begin(), distinct.end()) - distinct.begin() < 3)
            throw std::invalid_argument("trace: a closed curve needs at least 3 distinct control vertices");
    }

    Curve curve;
    curve.closed = closed;
    std::vector<Search> searches;
    curve.points.push_back(m.graph.curve_point(m.graph.node_of_vertex(control_vertices[0])));
    curve.control_points.push_back(0);
    for (int i = 0; i < pieces; ++i) {
        const int a = control_vertices[i], b = control_vertices[(i + 1) % n];
        const int target = m.graph.node_of_vertex(b);
        propagate_all(m.graph, m.fields, m.graph.node_of_vertex(a), target, searches);
        const std::vector<int> path = best_path(searches, target);
        for (size_t j = 1; j < path.size(); ++j) curve.points.push_back(m.graph.curve_point(path[j]));
        if (i + 1 < n) curve.control_points.push_back(static_cast<int>(curve.points.size()) - 1);
    }
    if (closed) curve.points.pop_back();  // back at the first control vertex
    return curve;
}

void LiveWire::seed(int v) {
    Impl& m = *impl_;
    m.check_vertex(v, "seed: vertex");
    const std::lock_guard<std::mutex> seeding(m.seed_mutex);
    const int source = m.graph.node_of_vertex(v);
    m.seed = v;
    const int n = static_cast<int>(m.fields.size());
    // Thread t advances searches t, t + threads, ... a chunk each in turn, so that on fewer
    // threads than variants every variant still grows from the seed at once.
    const int threads = std::max(1, std::min(max_threads(), n));
    try {
        parallel_for(
            threads,
            [&](int t) {
                std::vector<int> running;
                for (int i = t; i < n; i += threads) {
                    Impl::SeedSearch& s = *m.seeded[i];
                    const std::lock_guard<std::mutex> writing(s.mutex);
                    start(m.graph, m.fields[i], source, s.search);
                    s.source = source;
                    running.push_back(i);
                }
                while (!running.empty()) {
                    for (size_t k = 0; k < running.size();) {
                        const int i = running[k];
                        bool done;
                        {
                            const std::lock_guard<std::mutex> writing(m.seeded[i]->mutex);
                            done = advance(m.graph, m.fields[i], -1, kSeedChunk, m.seeded[i]->search);
                        }
                        if (done)
                            running.erase(running.begin() + static_cast<long>(k));
                        else
                            ++k;
                    }
                    m.notify_progress();
                    while (m.readers_waiting.load() > 0) std::this_thread::yield();
                }
            },
            1);
    } catch (...) {
        // No half-made propagation stays readable: path_to() then says there is no seed.
        for (const auto& s : m.seeded) {
            const std::lock_guard<std::mutex> writing(s->mutex);
            s->source = -1;
        }
        m.seed = -1;
        m.notify_progress();
        throw;
    }
}

std::optional<Curve> LiveWire::path_to_if_final(int w) const {
    Impl& m = *impl_;
    const int seed = m.seed;
    if (seed < 0) throw std::invalid_argument("path_to: no seed set (call seed first)");
    m.check_vertex(w, "path_to: vertex");
    m.check_connected(seed, w);
    return m.settled_path(seed, w);
}

Curve LiveWire::path_to(int w) const {
    Impl& m = *impl_;
    std::unique_lock<std::mutex> waiting(m.progress_mutex);
    for (;;) {
        if (std::optional<Curve> curve = path_to_if_final(w)) return *std::move(curve);
        m.progressed.wait(waiting);
    }
}

double curve_length(const Curve& curve) {
    double length = 0;
    const size_t n = curve.points.size();
    for (size_t i = 1; i < n; ++i) length += (curve.points[i].position - curve.points[i - 1].position).norm();
    if (curve.closed && n > 1) length += (curve.points[0].position - curve.points[n - 1].position).norm();
    return length;
}

}  // namespace lwr
