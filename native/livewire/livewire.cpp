#include "livewire/livewire.h"
#include "mesh/validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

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

// Runs fn(begin, end) over [0, n) split in two halves, one per core.
template <class Fn>
void parallel_ranges(int n, Fn fn) {
    run_both([&] { fn(n / 2, n); }, [&] { fn(0, n / 2); });
}

// Mesh vertices plus k points inside every edge (at t = (j + 1) / (k + 1) from the edge's smaller
// vertex), with arcs between every two nodes on the boundary of a face that do not lie on one
// edge, and between consecutive nodes along each edge. Nodes are numbered in order of first
// appearance over the faces, so that neighbours sit close in memory (Dijkstra is bound by the
// random accesses to its distance array). Adjacency in CSR form.
struct SteinerGraph {
    std::vector<MetricSite> site;  // per node; a vertex node has v0 == v1 and t == 0
    std::vector<Vec3> position;    // per node
    std::vector<int> vertex_node;  // per mesh vertex
    std::vector<int> offset, target;

    int size() const { return static_cast<int>(site.size()); }
    CurvePoint curve_point(int node) const {
        CurvePoint p;
        p.position = position[node];
        const MetricSite& s = site[node];
        if (s.v0 == s.v1) {
            p.vertex = s.v0;
        } else {
            p.edge_v0 = s.v0;
            p.edge_v1 = s.v1;
            p.t = s.t;
        }
        return p;
    }
};

// Calls fn(a, b) once for every arc: the chain along each edge, then the arcs across each face.
template <class Fn>
void for_each_arc(const SurfaceMesh& mesh, const SteinerGraph& g, const std::vector<int>& edge_first, int k, Fn fn) {
    for (int e = 0; e < mesh.edges_size(); ++e) {
        const int h = SurfaceMesh::halfedge_of_edge(e, 0);
        int prev = g.vertex_node[std::min(mesh.from_vertex(h), mesh.to_vertex(h))];
        for (int j = 0; j < k; ++j) {
            fn(prev, edge_first[e] + j);
            prev = edge_first[e] + j;
        }
        fn(prev, g.vertex_node[std::max(mesh.from_vertex(h), mesh.to_vertex(h))]);
    }
    for (int f = 0; f < mesh.faces_size(); ++f) {
        std::array<int, 3> edge, corner;  // corner[i] is the node opposite edge[i]
        int h = mesh.halfedge_of_face(f);
        for (int i = 0; i < 3; ++i, h = mesh.next(h)) {
            edge[i] = SurfaceMesh::edge(h);
            corner[i] = g.vertex_node[mesh.to_vertex(mesh.next(h))];
        }
        for (int i = 0; i < 3; ++i)
            for (int a = 0; a < k; ++a) {
                const int x = edge_first[edge[i]] + a;
                fn(corner[i], x);
                for (int j = i + 1; j < 3; ++j)
                    for (int b = 0; b < k; ++b) fn(x, edge_first[edge[j]] + b);
            }
    }
}

SteinerGraph build_graph(const SurfaceMesh& mesh, int k) {
    SteinerGraph g;
    const int n_vertices = mesh.vertices_size(), n_edges = mesh.edges_size();
    const size_t n_nodes = static_cast<size_t>(n_vertices) + static_cast<size_t>(n_edges) * k;
    g.site.reserve(n_nodes);
    g.position.reserve(n_nodes);
    g.vertex_node.assign(n_vertices, -1);
    std::vector<int> edge_first(n_edges, -1);  // node of the edge's point j is edge_first + j
    auto add_vertex = [&](int v) {
        if (g.vertex_node[v] >= 0) return;
        g.vertex_node[v] = g.size();
        g.site.push_back({v, v, 0.0});
        g.position.push_back(mesh.position(v));
    };
    for (int f = 0; f < mesh.faces_size(); ++f) {
        for (int v : mesh.face_vertices(f)) add_vertex(v);
        int h = mesh.halfedge_of_face(f);
        for (int i = 0; i < 3; ++i, h = mesh.next(h)) {
            const int e = SurfaceMesh::edge(h);
            if (edge_first[e] >= 0) continue;
            const int v0 = std::min(mesh.from_vertex(h), mesh.to_vertex(h));
            const int v1 = std::max(mesh.from_vertex(h), mesh.to_vertex(h));
            edge_first[e] = g.size();
            for (int j = 0; j < k; ++j) {
                const double t = double(j + 1) / (k + 1);
                g.site.push_back({v0, v1, t});
                g.position.push_back((1 - t) * mesh.position(v0) + t * mesh.position(v1));
            }
        }
    }
    for (int v = 0; v < n_vertices; ++v)
        if (!mesh.is_deleted_vertex(v)) add_vertex(v);  // isolated vertices: nodes without arcs

    // CSR in two passes over the arcs (counting, then filling): no arc list in memory.
    const int n = g.size();
    g.offset.assign(n + 1, 0);
    for_each_arc(mesh, g, edge_first, k, [&](int a, int b) {
        ++g.offset[a + 1];
        ++g.offset[b + 1];
    });
    std::partial_sum(g.offset.begin(), g.offset.end(), g.offset.begin());
    g.target.resize(g.offset[n]);
    std::vector<int> fill(g.offset.begin(), g.offset.end() - 1);
    for_each_arc(mesh, g, edge_first, k, [&](int a, int b) {
        g.target[fill[a]++] = b;
        g.target[fill[b]++] = a;
    });
    return g;
}

// Arc costs of one metric field, aligned with SteinerGraph::target. Left uninitialised by the
// allocation so that the parallel workers touch (and fault in) their own halves.
using ArcCosts = std::unique_ptr<float[]>;

std::vector<ArcCosts> arc_costs(const SteinerGraph& g, const std::vector<MetricField>& fields) {
    std::vector<ArcCosts> cost;
    for (size_t i = 0; i < fields.size(); ++i) cost.emplace_back(new float[g.target.size()]);
    parallel_ranges(g.size(), [&](int begin, int end) {
        for (int u = begin; u < end; ++u) {
            const MetricSite& su = g.site[u];
            for (int a = g.offset[u]; a < g.offset[u + 1]; ++a) {
                const int v = g.target[a];
                const MetricSite& sv = g.site[v];
                const Vec3 e = g.position[v] - g.position[u];
                for (size_t i = 0; i < fields.size(); ++i)
                    cost[i][a] = static_cast<float>(step_cost(fields[i], su, sv, e));
            }
        }
    });
    return cost;
}

// Min-heap of nodes keyed by tentative distance, 4-ary (half the depth of a binary heap) and
// indexed, so a node whose distance drops moves up in place instead of being pushed again.
class NodeHeap {
public:
    void reset(int n_nodes) {
        slot_.assign(n_nodes, -1);
        heap_.clear();
    }
    bool empty() const { return heap_.empty(); }
    //! Inserts the node, or lowers its key if it is queued already.
    void push_or_decrease(int node, float dist) {
        int i = slot_[node];
        if (i < 0) {
            i = static_cast<int>(heap_.size());
            heap_.push_back({dist, node});
        }
        sift_up(i, {dist, node});
    }
    std::pair<int, float> pop() {
        const Entry top = heap_[0];
        const Entry last = heap_.back();
        heap_.pop_back();
        slot_[top.node] = -1;
        if (!heap_.empty()) sift_down(last);
        return {top.node, top.dist};
    }

private:
    struct Entry {
        float dist;
        int node;
    };
    void place(int i, const Entry& e) {
        heap_[i] = e;
        slot_[e.node] = i;
    }
    void sift_up(int i, const Entry& e) {
        while (i > 0) {
            const int parent = (i - 1) / 4;
            if (heap_[parent].dist <= e.dist) break;
            place(i, heap_[parent]);
            i = parent;
        }
        place(i, e);
    }
    void sift_down(const Entry& e) {
        const int n = static_cast<int>(heap_.size());
        int i = 0;
        for (;;) {
            const int first = 4 * i + 1;
            if (first >= n) break;
            int best = first;
            for (int c = first + 1; c < std::min(first + 4, n); ++c)
                if (heap_[c].dist < heap_[best].dist) best = c;
            if (heap_[best].dist >= e.dist) break;
            place(i, heap_[best]);
            i = best;
        }
        place(i, e);
    }
    std::vector<int> slot_;  // per node: index in heap_, or -1
    std::vector<Entry> heap_;
};

// Distances (float: half the memory traffic, ample precision for choosing paths) and
// shortest-path predecessors from one source.
struct Search {
    std::vector<float> dist;
    std::vector<int> pred;
    NodeHeap heap;  // kept with the search so that repeated searches reuse its memory
};

// Dijkstra; stops once `stop_at` is settled (-1: never).
void propagate(const SteinerGraph& g, const float* cost, int source, int stop_at, Search& s) {
    s.dist.assign(g.size(), kUnreached);
    s.pred.assign(g.size(), -1);
    s.heap.reset(g.size());
    s.dist[source] = 0;
    s.heap.push_or_decrease(source, 0.0f);
    while (!s.heap.empty()) {
        const auto [u, d] = s.heap.pop();
        if (u == stop_at) break;
        for (int a = g.offset[u]; a < g.offset[u + 1]; ++a) {
            const int v = g.target[a];
            const float nd = d + cost[a];
            if (nd < s.dist[v]) {
                s.dist[v] = nd;
                s.pred[v] = u;
                s.heap.push_or_decrease(v, nd);
            }
        }
    }
}

// Runs one propagation per field (in parallel when there are two).
void propagate_all(const SteinerGraph& g, const std::vector<ArcCosts>& costs, int source,
                   int stop_at, std::vector<Search>& searches) {
    searches.resize(costs.size());
    if (costs.size() == 1) {
        propagate(g, costs[0].get(), source, stop_at, searches[0]);
        return;
    }
    run_both([&] { propagate(g, costs[1].get(), source, stop_at, searches[1]); },
             [&] { propagate(g, costs[0].get(), source, stop_at, searches[0]); });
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
    std::vector<ArcCosts> costs;  // one per metric field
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
    m.component = connected_components(m.mesh);
    std::vector<MetricField> fields;
    // The graph does not depend on the metric: build both at once.
    run_both([&] { m.graph = build_graph(m.mesh, options.steiner_points); },
             [&] {
                 if (options.metric == LiveWireOptions::Metric::Anisotropic) {
                     m.curvature = principal_curvatures(m.mesh, options.curvature_smoothing);
                     fields.push_back(anisotropic_metric(m.curvature, PrincipalDirection::Max, options.alpha));
                     fields.push_back(anisotropic_metric(m.curvature, PrincipalDirection::Min, options.alpha));
                 } else {
                     fields.emplace_back();
                 }
             });
    m.costs = arc_costs(m.graph, fields);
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
    curve.points.push_back(m.graph.curve_point(m.graph.vertex_node[control_vertices[0]]));
    curve.control_points.push_back(0);
    for (int i = 0; i < pieces; ++i) {
        const int a = control_vertices[i], b = control_vertices[(i + 1) % n];
        const int target = m.graph.vertex_node[b];
        propagate_all(m.graph, m.costs, m.graph.vertex_node[a], target, searches);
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
    propagate_all(m.graph, m.costs, m.graph.vertex_node[v], -1, m.spare);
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
    for (int node : best_path(m.seeded, m.graph.vertex_node[w])) curve.points.push_back(m.graph.curve_point(node));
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
