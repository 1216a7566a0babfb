#include "livewire/livewire.h"
#include "mesh/validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>

namespace lwr {

namespace {

constexpr int kMaxSteinerPoints = 16;
constexpr float kUnreached = std::numeric_limits<float>::infinity();

// Runs a on another thread and b on this one (the machine budget is two cores); an exception
// on the other thread is rethrown here instead of terminating the process.
template <class A, class B>
void run_both(A&& a, B&& b) {
    std::exception_ptr error;
    std::thread other([&] {
        try {
            a();
        } catch (...) {
            error = std::current_exception();
        }
    });
    try {
        b();
    } catch (...) {
        other.join();
        throw;
    }
    other.join();
    if (error) std::rethrow_exception(error);
}

// Mesh vertices plus k points inside every edge (at t = (j + 1) / (k + 1) from the edge's smaller
// vertex), with arcs between every two nodes on the boundary of a face that do not lie on one
// edge, and between consecutive nodes along each edge. Implicit: node v is vertex v, node
// n_vertices + k e + j is point j of edge e, and the arcs of a node are enumerated from the mesh
// around it: nothing per node or per arc is stored (1M faces have 40M arcs), only a record per edge.
class SteinerGraph {
public:
    SteinerGraph() = default;
    SteinerGraph(const SurfaceMesh& mesh, int k) : mesh_(&mesh), k_(k), n_vertices_(mesh.vertices_size()) {
        for (int j = 0; j < k; ++j) t_[j] = double(j + 1) / (k + 1);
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
    }

    int size() const { return n_vertices_ + k_ * mesh_->edges_size(); }
    bool is_vertex(int node) const { return node < n_vertices_; }
    int first_point(int e) const { return n_vertices_ + k_ * e; }
    //! Edge and index along it of a node that is not a vertex.
    std::pair<int, int> point_of(int node) const {
        const int i = node - n_vertices_, e = i / k_;
        return {e, i - e * k_};
    }
    //! Parameter of point j from the edge's smaller vertex.
    double t(int j) const { return t_[j]; }
    std::pair<int, int> edge_vertices(int e) const { return {edges_[e].v0, edges_[e].v1}; }
    static Vec3 point_position(const Vec3& p0, const Vec3& p1, double t) { return (1 - t) * p0 + t * p1; }

    CurvePoint curve_point(int node) const {
        CurvePoint p;
        if (is_vertex(node)) {
            p.vertex = node;
            p.position = mesh_->position(node);
            return p;
        }
        const auto [e, j] = point_of(node);
        std::tie(p.edge_v0, p.edge_v1) = edge_vertices(e);
        p.t = t(j);
        p.position = point_position(mesh_->position(p.edge_v0), mesh_->position(p.edge_v1), p.t);
        return p;
    }

    //! Calls on_vertex(w) for every neighbour of vertex v that is a mesh vertex, and
    //! on_points(e, j0, j1, v0, v1) for its neighbours that are points j0 <= j < j1 of edge
    //! e = (v0, v1), v0 < v1.
    template <class OnVertex, class OnPoints>
    void for_each_neighbor_of_vertex(int v, OnVertex&& on_vertex, OnPoints&& on_points) const {
        const SurfaceMesh& m = *mesh_;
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
    const SurfaceMesh* mesh_ = nullptr;
    int k_ = 0, n_vertices_ = 0;
    std::array<double, kMaxSteinerPoints> t_{};
    // Per edge: vertices v0 < v1, and per side (face of the halfedge v0 -> v1, then of v1 -> v0)
    // the opposite corner and the face's edges from it to v0 and to v1 (-1 on a border), so that
    // a point's neighbours come from one record instead of a walk through the halfedges.
    struct EdgeRecord {
        int v0, v1;
        int corner[2], to_v0[2], to_v1[2];
    };
    std::vector<EdgeRecord> edges_;
};

// What the search reads of a mesh vertex under one metric field: position and tensor (float:
// distances are float anyway).
struct VertexSite {
    Vec3 p;
    Eigen::Vector3f a;
};

std::vector<VertexSite> vertex_sites(const SurfaceMesh& mesh, const MetricField& field) {
    std::vector<VertexSite> sites(mesh.vertices_size());
    for (int v = 0; v < mesh.vertices_size(); ++v) {
        sites[v].p = mesh.position(v);
        sites[v].a = field.isotropic() ? Eigen::Vector3f::Zero() : Eigen::Vector3f(field.a[v].cast<float>());
    }
    return sites;
}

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

// The arc cost, step_cost of metric.h in float. Symmetric: e only flips sign.
float arc_cost(const NodeSite& a, const NodeSite& b) {
    const Eigen::Vector3f e = (b.p - a.p).cast<float>();
    return step_cost_of_squared_norms(interpolated_squared_norm(a.a0, a.a1, a.t, e),
                                      interpolated_squared_norm(b.a0, b.a1, b.t, e));
}

// Monotone priority queue of nodes keyed by non-negative float distance (a radix heap on the
// key's bits, which order like the floats): pushes must not be below the last key popped, as
// in Dijkstra. A node whose distance drops is pushed again; the caller skips stale entries.
class RadixHeap {
public:
    void clear() {
        for (auto& b : buckets_) b.clear();
        last_ = 0;
        size_ = 0;
    }
    bool empty() const { return size_ == 0; }
    void push(float key, int node) {
        const uint32_t k = bits(key);
        buckets_[bucket(k)].push_back({k, node});
        ++size_;
    }
    std::pair<float, int> pop() {
        if (buckets_[0].empty()) {
            size_t i = 1;
            while (buckets_[i].empty()) ++i;
            std::vector<Entry>& b = buckets_[i];
            last_ = std::min_element(b.begin(), b.end(), [](const Entry& x, const Entry& y) {
                        return x.key < y.key;
                    })->key;
            for (const Entry& x : b) buckets_[bucket(x.key)].push_back(x);
            b.clear();
        }
        const Entry top = buckets_[0].back();
        buckets_[0].pop_back();
        --size_;
        float key;
        std::memcpy(&key, &top.key, sizeof key);
        return {key, top.node};
    }

private:
    struct Entry {
        uint32_t key;
        int node;
    };
    static uint32_t bits(float key) {
        uint32_t k;
        std::memcpy(&k, &key, sizeof k);
        return k;
    }
    // Entries differing from last_ first at bit b - 1 go to bucket b; equal to last_: bucket 0.
    size_t bucket(uint32_t k) const { return k == last_ ? 0 : 32 - __builtin_clz(k ^ last_); }
    std::array<std::vector<Entry>, 33> buckets_;
    uint32_t last_ = 0;
    size_t size_ = 0;
};

// Distances (float: half the memory traffic, ample precision for choosing paths) and
// shortest-path predecessors from one source, apart: most accesses only read a distance.
struct Search {
    std::vector<float> dist;
    std::vector<int> pred;
    RadixHeap heap;  // kept with the search so that repeated searches reuse its memory
};

// Dijkstra; stops once `stop_at` is settled (-1: never).
void propagate(const SteinerGraph& g, const std::vector<VertexSite>& site_vector, int source, int stop_at, Search& s) {
    s.dist.assign(g.size(), kUnreached);
    s.pred.assign(g.size(), -1);
    s.heap.clear();
    float* const dist = s.dist.data();
    int* const pred = s.pred.data();
    const VertexSite* const sites = site_vector.data();
    RadixHeap& heap = s.heap;
    dist[source] = 0;
    heap.push(0.0f, source);
    while (!heap.empty()) {
        // Named copies, not a structured binding: lambdas below capture them (C++17).
        const auto top = heap.pop();
        const float d = top.first;
        const int u = top.second;
        if (d != dist[u]) continue;  // stale: u was reached cheaper since
        if (u == stop_at) break;
        NodeSite su;
        auto relax = [&](int v, const NodeSite& sv) {
            const float nd = d + arc_cost(su, sv);
            if (nd < dist[v]) {
                dist[v] = nd;
                pred[v] = u;
                heap.push(nd, v);
            }
        };
        // A neighbour at distance <= d cannot improve (costs are >= 0): skip it before paying
        // for its cost. That is every settled neighbour.
        auto on_vertex = [&](int w) {
            if (dist[w] > d) relax(w, vertex_node_site(sites[w]));
        };
        auto on_points = [&](int e, int j0, int j1, int v0, int v1) {
            const int first = g.first_point(e);
            const VertexSite &s0 = sites[v0], &s1 = sites[v1];
            for (int j = j0; j < j1; ++j)
                if (dist[first + j] > d) relax(first + j, point_node_site(s0, s1, g.t(j)));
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
}

// Runs one propagation per field (in parallel when there are two).
void propagate_all(const SteinerGraph& g, const std::vector<std::vector<VertexSite>>& sites, int source,
                   int stop_at, std::vector<Search>& searches) {
    searches.resize(sites.size());
    if (sites.size() == 1) {
        propagate(g, sites[0], source, stop_at, searches[0]);
        return;
    }
    run_both([&] { propagate(g, sites[1], source, stop_at, searches[1]); },
             [&] { propagate(g, sites[0], source, stop_at, searches[0]); });
}

// The cheapest search's node path source -> w (w reachable in at least one of them).
std::vector<int> best_path(const std::vector<Search>& searches, int w) {
    const Search* best = &searches[0];
    for (const Search& s : searches)
        if (s.dist[w] < best->dist[w]) best = &s;
    std::vector<int> path;
    const size_t bound = best->pred.size();
    for (int u = w; u != -1 && path.size() <= bound; u = best->pred[u]) path.push_back(u);
    std::reverse(path.begin(), path.end());
    return path;
}

std::vector<int> connected_components(const SurfaceMesh& mesh) {
    std::vector<int> parent(mesh.vertices_size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (int f = 0; f < mesh.faces_size(); ++f) {
        const auto fv = mesh.face_vertices(f);
        for (int i = 1; i < 3; ++i) parent[find(fv[i])] = find(fv[0]);
    }
    for (int v = 0; v < mesh.vertices_size(); ++v) parent[v] = find(v);
    return parent;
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
    std::vector<std::vector<VertexSite>> sites;  // one per metric field
    // seed() propagates into `spare` and swaps it in, so path_to() (under result_mutex) always
    // reads a complete propagation, even while another thread seeds.
    std::mutex seed_mutex, result_mutex;
    int seed = -1;
    std::vector<Search> seeded, spare;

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
    const long long nodes = m.mesh.vertices_size() + static_cast<long long>(options.steiner_points) * m.mesh.edges_size();
    if (nodes > std::numeric_limits<int>::max())
        throw std::invalid_argument("LiveWire: " + std::to_string(m.mesh.edges_size()) + " edges with " +
                                    std::to_string(options.steiner_points) +
                                    " Steiner points each are too many graph nodes; use fewer points");
    // The graph does not depend on the metric: build both at once.
    run_both(
        [&] {
            m.component = connected_components(m.mesh);
            m.graph = SteinerGraph(m.mesh, options.steiner_points);
        },
        [&] {
            if (options.metric == LiveWireOptions::Metric::Anisotropic) {
                m.curvature = principal_curvatures(m.mesh, options.curvature_smoothing);
                for (PrincipalDirection d : {PrincipalDirection::Max, PrincipalDirection::Min})
                    m.sites.push_back(vertex_sites(m.mesh, anisotropic_metric(m.curvature, d, options.alpha)));
            } else {
                m.sites.push_back(vertex_sites(m.mesh, MetricField()));
            }
        });
}

LiveWire::~LiveWire() = default;
LiveWire::LiveWire(LiveWire&&) noexcept = default;
LiveWire& LiveWire::operator=(LiveWire&&) noexcept = default;

const SurfaceMesh& LiveWire::mesh() const { return impl_->mesh; }
const Curvature& LiveWire::curvature() const { return impl_->curvature; }
int LiveWire::seed_vertex() const {
    const std::lock_guard<std::mutex> reading(impl_->result_mutex);
    return impl_->seed;
}

Curve LiveWire::trace(const std::vector<int>& control_vertices, bool closed) const {
    const Impl& m = *impl_;
    const int n = static_cast<int>(control_vertices.size());
    if (n < 2)
        throw std::invalid_argument("trace: need at least two control vertices, got " + std::to_string(n));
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
    curve.points.push_back(m.graph.curve_point(control_vertices[0]));
    curve.control_points.push_back(0);
    for (int i = 0; i < pieces; ++i) {
        const int a = control_vertices[i], b = control_vertices[(i + 1) % n];
        const int target = b;
        propagate_all(m.graph, m.sites, a, target, searches);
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
    propagate_all(m.graph, m.sites, v, -1, m.spare);
    const std::lock_guard<std::mutex> publishing(m.result_mutex);
    m.seeded.swap(m.spare);
    m.seed = v;
}

Curve LiveWire::path_to(int w) const {
    Impl& m = *impl_;
    const std::lock_guard<std::mutex> reading(m.result_mutex);
    if (m.seed < 0) throw std::invalid_argument("path_to: no seed set (call seed first)");
    m.check_vertex(w, "path_to: vertex");
    m.check_connected(m.seed, w);
    Curve curve;
    for (int node : best_path(m.seeded, w)) curve.points.push_back(m.graph.curve_point(node));
    curve.control_points.push_back(0);
    if (curve.points.size() > 1) curve.control_points.push_back(static_cast<int>(curve.points.size()) - 1);
    return curve;
}

double curve_length(const Curve& curve) {
    double length = 0;
    const size_t n = curve.points.size();
    for (size_t i = 1; i < n; ++i) length += (curve.points[i].position - curve.points[i - 1].position).norm();
    if (curve.closed && n > 1) length += (curve.points[0].position - curve.points[n - 1].position).norm();
    return length;
}

}  // namespace lwr
