#include "remeshing/sizing.h"

#include "mesh/parallel.h"
#include "spatial/aabb_tree.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace lwr {

namespace {

// One call shrinks a factor at most this much: the mesh needs an iteration to follow the field,
// and the error measured meanwhile still reflects the old lengths.
constexpr double kMaxShrink = 0.5;
// At a coarse bend (see sample_count()) the lengths may have far to go: the reference's long
// edges down to the bound's scale within the iterations.
constexpr double kMaxCoarseShrink = 0.25;
// Margin of the search hint around the last distance of a sample, in local lengths.
constexpr double kHintMargin = 0.05;
// At most this fraction of the samples refine per call.
constexpr double kMaxOverFraction = 0.1;
// Samples closer than this fraction of the target are measured every kRecheckEvery-th call.
constexpr double kRecheck = 0.5;
constexpr int kRecheckEvery = 3;
// A coarse bend (see sample_count()) gets a sample per this many local lengths, at most
// kMaxEdgeSamples.
constexpr double kSampleSpacing = 2;
constexpr int kMaxEdgeSamples = 64;
// At a coarse bend no length shrinks below this many targets (unless min_factor allows it): the
// chord across a bend of 90 degrees at that length cuts it by about the target. Nor below
// kMinCoarseFactor of its base, which bounds the vertex count by the base's under any bound (a
// bound far below the faces' size makes every edge a coarse bend).
constexpr double kMinSizeTargets = 3, kMinCoarseFactor = 1.0 / 32;

Vec3 row(const Points& V, int i) { return V.row(i).transpose(); }

}  // namespace

std::vector<ReferenceEdge> reference_edges(const Points& V, const Faces& F) {
    struct Side {
        int a, b, face;
    };
    std::vector<Side> sides;
    sides.reserve(3 * F.rows());
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3);
            sides.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f)});
        }
    std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
        return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.face < y.face;
    });
    auto normal = [&](int f) {
        const Vec3 a = row(V, F(f, 0));
        return Vec3((row(V, F(f, 1)) - a).cross(row(V, F(f, 2)) - a).normalized());
    };
    std::vector<ReferenceEdge> edges;
    std::vector<double> bends;  // sin(theta / 2) of each edge's faces' normals
    double total = 0;
    for (size_t i = 0; i < sides.size();) {
        size_t j = i + 1;
        while (j < sides.size() && sides[j].a == sides[i].a && sides[j].b == sides[i].b) ++j;
        double bend = 0;  // a border or non-manifold edge: none
        if (j == i + 2) {
            const Vec3 n0 = normal(sides[i].face), n1 = normal(sides[i + 1].face);
            // sin(theta / 2) = |n0 - n1| / 2 for unit normals theta apart (0 for a degenerate face)
            if (n0.allFinite() && n1.allFinite()) bend = std::min(1.0, 0.5 * (n0 - n1).norm());
        }
        const double length = (row(V, sides[i].a) - row(V, sides[i].b)).norm();
        edges.push_back({sides[i].a, sides[i].b, length, 0});
        bends.push_back(bend);
        total += length;
        i = j;
    }
    const double mean = edges.empty() ? 0 : total / static_cast<double>(edges.size());
    for (size_t e = 0; e < edges.size(); ++e) edges[e].cut = bend_cut(std::min(edges[e].length, mean), bends[e]);
    return edges;
}

SizingField::SizingField(Points V, Faces F, std::vector<double> base, double min_factor, double min_size,
                         double gradation)
    : V_(std::move(V)),
      F_(std::move(F)),
      base_(std::move(base)),
      min_factor_(min_factor),
      min_size_(min_size),
      gradation_(gradation) {
    const int n = static_cast<int>(V_.rows());
    if (static_cast<int>(base_.size()) != n)
        throw std::invalid_argument("SizingField: base has " + std::to_string(base_.size()) + " lengths for " +
                                    std::to_string(n) + " vertices");
    for (int i = 0; i < n; ++i)
        if (!(base_[i] > 0) || !std::isfinite(base_[i]))
            throw std::invalid_argument("SizingField: base length of vertex " + std::to_string(i) + " is not positive");
    for (const ReferenceEdge& e : reference_edges(V_, F_)) {
        edges_.push_back({e.a, e.b});
        cut_.push_back(e.cut);
        length_.push_back(e.length);
    }
    adjacency_start_.assign(n + 1, 0);
    for (const auto& e : edges_) ++adjacency_start_[e[0] + 1], ++adjacency_start_[e[1] + 1];
    for (int i = 0; i < n; ++i) adjacency_start_[i + 1] += adjacency_start_[i];
    adjacency_.resize(adjacency_start_[n]);
    std::vector<int> fill(adjacency_start_.begin(), adjacency_start_.end() - 1);
    for (const auto& e : edges_) adjacency_[fill[e[0]]++] = e[1], adjacency_[fill[e[1]]++] = e[0];
    adjacency_length_.resize(adjacency_.size());
    for (int i = 0; i < n; ++i)
        for (int k = adjacency_start_[i]; k < adjacency_start_[i + 1]; ++k)
            adjacency_length_[k] = (row(V_, i) - row(V_, adjacency_[k])).norm();
    area_.resize(F_.rows());
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
        area_[f] = 0.5 * (row(V_, F_(f, 1)) - row(V_, F_(f, 0))).cross(row(V_, F_(f, 2)) - row(V_, F_(f, 0))).norm();
    factor_.assign(n, 1.0);
    grade();
}

double SizingField::expected_vertices() const {
    double count = 0;
    for (Eigen::Index f = 0; f < F_.rows(); ++f) {
        const double s = (size_[F_(f, 0)] + size_[F_(f, 1)] + size_[F_(f, 2)]) / 3.0;
        count += 2.0 * area_[f] / (std::sqrt(3.0) * s * s);
    }
    return count;
}

namespace {

// The integral over a triangle of area A of 1 / s^2, s linear with values a, b, c at the corners:
// 2 A times the second divided difference of -ln s (whose second derivative is 1 / s^2).
double inverse_square_integral(double area, double a, double b, double c) {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    // Nearly equal sizes: the mean's value, within (c - a)^2 / a^2 of the integral.
    if (c - a < 1e-4 * a) {
        const double s = (a + b + c) / 3;
        return area / (s * s);
    }
    // First divided differences of -ln s: -ln(y / x) / (y - x), -1 / x when y == x.
    auto first = [](double x, double y) { return y > x ? -std::log1p((y - x) / x) / (y - x) : -1 / x; };
    return 2 * area * (first(b, c) - first(a, b)) / (c - a);
}

}  // namespace

double SizingField::integrated_vertices() const {
    double count = 0;
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
        count +=
            2 / std::sqrt(3.0) * inverse_square_integral(area_[f], size_[F_(f, 0)], size_[F_(f, 1)], size_[F_(f, 2)]);
    return count;
}

double SizingField::integrated_edge_vertices() const {
    double count = 0;
    for (size_t e = 0; e < edges_.size(); ++e) {
        const auto [a, b] = edges_[e];
        const double length = length_[e], lo = std::min(size_[a], size_[b]), hi = std::max(size_[a], size_[b]);
        if (!(lo > 0)) continue;
        // The integral of 1 / size, linear from lo to hi along the edge.
        count += hi > lo ? length * std::log1p((hi - lo) / lo) / (hi - lo) : length / lo;
    }
    return count;
}

bool SizingField::has_coarse_bends(double coarse_cut) const {
    for (size_t e = 0; e < edges_.size(); ++e)
        if (coarse_bend(static_cast<int>(e), coarse_cut)) return true;
    return false;
}

void SizingField::scale_to_vertices(double count) {
    // The gradation term does not scale with the base: two rounds come close enough.
    for (int round = 0; round < 2; ++round) {
        const double expected = expected_vertices();
        if (!(expected > 0) || !(count > 0) || !std::isfinite(expected / count)) return;  // no area
        scale_base(std::sqrt(expected / count));
    }
}

void SizingField::cap_by_curvature(const std::vector<double>& kappa, double target, double coarse_cut) {
    if (has_coarse_bends(coarse_cut)) cap_where_cut(kappa, coarse_cut, target);
}

void SizingField::cap_lines_by_turn(const std::vector<double>& kappa, double target) {
    cap_where_cut(kappa, target, target);
}

void SizingField::cap_where_cut(const std::vector<double>& kappa, double cut, double target) {
    bool changed = false;
    for (size_t i = 0; i < kappa.size() && i < size_.size(); ++i) {
        // A chord of length s cuts a bend of curvature kappa by kappa s^2 / 8.
        if (!(kappa[i] > 0) || !(kappa[i] * size_[i] * size_[i] / 8 > cut)) continue;
        const double length = std::sqrt(8 * target / kappa[i]);
        factor_[i] = std::max(min_factor_, std::min(factor_[i], length / base_[i]));
        changed = true;
    }
    if (changed) grade();
}

void SizingField::scale_base(double s) {
    for (double& b : base_) b *= s;
    grade();
}

// size(i) = min over reference vertices j of base(j) factor(j) + gradation * path length(i, j):
// a shortest-path problem with every vertex a source (Dijkstra). Only the vertices that lower a
// neighbour start in the queue: one that lowers none keeps its own length, and so do its
// neighbours as far as it is concerned (they only go down meanwhile). Sums of non-negative steps
// round monotonically, so the result is the least path sum whatever the order of the updates.
void SizingField::grade() {
    const int n = static_cast<int>(V_.rows());
    size_.resize(n);
    for (int i = 0; i < n; ++i) size_[i] = std::max(min_size_, base_[i] * factor_[i]);
    using Entry = std::pair<double, int>;
    std::vector<Entry> active;
    for (int i = 0; i < n; ++i)
        for (int k = adjacency_start_[i]; k < adjacency_start_[i + 1]; ++k)
            if (size_[i] + gradation_ * adjacency_length_[k] < size_[adjacency_[k]]) {
                active.emplace_back(size_[i], i);
                break;
            }
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue(std::greater<>(), std::move(active));
    while (!queue.empty()) {
        const auto [s, i] = queue.top();
        queue.pop();
        if (s > size_[i]) continue;
        for (int k = adjacency_start_[i]; k < adjacency_start_[i + 1]; ++k) {
            const int j = adjacency_[k];
            const double candidate = s + gradation_ * adjacency_length_[k];
            if (candidate < size_[j]) {
                size_[j] = candidate;
                queue.emplace(candidate, j);
            }
        }
    }
}

int SizingField::sample_count(int i, double coarse_cut) const {
    // A group is a vertex or an edge of the reference. A coarse bend gets a sample per
    // kSampleSpacing local lengths, other edges their midpoint: on a coarse reference the
    // remesh's edges are much shorter than the reference's, and a bend the remesh cuts between
    // an edge's midpoint and its ends went unseen.
    const int n = static_cast<int>(V_.rows());
    if (i < n || !coarse_bend(i - n, coarse_cut)) return 1;
    const auto [a, b] = edges_[i - n];
    const double length = (row(V_, a) - row(V_, b)).norm();
    return std::clamp(static_cast<int>(std::ceil(length / (kSampleSpacing * std::min(size_[a], size_[b])))), 1,
                      kMaxEdgeSamples);
}

Vec3 SizingField::sample_point(int i, int j, int k) const {
    const int n = static_cast<int>(V_.rows());
    if (i < n) return row(V_, i);
    const Vec3 pa = row(V_, edges_[i - n][0]), pb = row(V_, edges_[i - n][1]);
    return k == 1 ? Vec3(0.5 * (pa + pb)) : Vec3(pa + (j + 0.5) / k * (pb - pa));
}

ErrorSample SizingField::cap_by_error(const SurfaceMesh& mesh, double target, bool fixed_count, double coarse_cut) {
    const int n = static_cast<int>(V_.rows()), ne = static_cast<int>(edges_.size());
    const int groups = n + ne;
    // Only its distances are read: the tree of cheaper splits gives the same.
    const AabbTree current(mesh.points(), mesh.faces(), AabbTree::Split::Middle);
    if (distance_.empty()) distance_.assign(groups, -1.0);
    ++calls_;
    parallel_for(groups, [&](int i) {
        // Samples well within the target are measured every third call only: the mesh changes
        // little between iterations.
        if (distance_[i] >= 0 && distance_[i] < kRecheck * target && (i + calls_) % kRecheckEvery != 0) return;
        const int a = i < n ? i : edges_[i - n][0], b = i < n ? i : edges_[i - n][1];
        // The last distance, with a margin, prunes the search well (a miss only costs a second search).
        const double s = std::max(size_[a], size_[b]);
        const double hint = distance_[i] < 0 ? 0.25 * s * s : std::pow(2 * distance_[i] + kHintMargin * s, 2);
        double d = 0;
        const int k = sample_count(i, coarse_cut);
        for (int j = 0; j < k; ++j) d = std::max(d, current.closest_point(sample_point(i, j, k), hint).sq_distance);
        distance_[i] = std::sqrt(d);
    });
    // Where the target cannot be met everywhere with the lengths at hand (a fixed vertex count),
    // only the worst samples refine per call, so that the error evens out instead of every
    // length shrinking and the count steering scaling them all back up.
    if (fixed_count) {
        std::vector<double> sorted = distance_;
        const auto quantile = sorted.begin() + static_cast<long>((1 - kMaxOverFraction) * (sorted.size() - 1));
        std::nth_element(sorted.begin(), quantile, sorted.end());
        target = std::max(target, *quantile);
    }
    ErrorSample result;
    std::vector<double> ratio(n, 1.0);  // per reference vertex: the smallest shrink ratio
    std::vector<char> coarse(n, 0);     // per reference vertex: at a coarse bend over the target
    // The other direction, near coarse bends: a remesh edge whose ends lie on the reference may
    // still pass far off it, across a concave bend whose reference samples lie near other edges.
    // Its midpoint, measured against the reference, shrinks the lengths of the reference face
    // nearest it. Dense references have no coarse bends, and their remesh edges are no such chords.
    std::vector<char> at_bend(n, 0);
    bool any_bend = false;
    for (size_t e = 0; e < edges_.size(); ++e)
        if (coarse_bend(static_cast<int>(e), coarse_cut))
            at_bend[edges_[e][0]] = at_bend[edges_[e][1]] = any_bend = true;
    if (any_bend) {
        if (!reference_) reference_ = std::make_unique<AabbTree>(V_, F_);
        const int me = mesh.edges_size();
        std::vector<double> dist(me, 0);
        std::vector<int> near(me, -1);
        parallel_for(me, [&](int e) {
            if (mesh.is_deleted_edge(e)) return;
            const Vec3 c = 0.5 * (mesh.position(mesh.to_vertex(2 * e)) + mesh.position(mesh.to_vertex(2 * e + 1)));
            const ClosestPoint cp = reference_->closest_point(c);
            // Only the offset off the nearest face's plane: a chord across a bend passes off it,
            // while an edge beyond an open border's outline (a cut notch, the remesh across a
            // zero-area face) lies in it, which shorter lengths do not take back. A zero-area
            // face has no plane to be off.
            const Vec3 p0 = row(V_, F_(cp.face, 0));
            const Vec3 normal = (row(V_, F_(cp.face, 1)) - p0).cross(row(V_, F_(cp.face, 2)) - p0);
            if (!(normal.norm() > 0)) return;
            dist[e] = std::abs((c - cp.point).dot(normal.normalized()));
            near[e] = cp.face;
        });
        for (int e = 0; e < me; ++e) {
            if (near[e] < 0) continue;
            const int f = near[e];
            if (!at_bend[F_(f, 0)] && !at_bend[F_(f, 1)] && !at_bend[F_(f, 2)]) continue;
            result.max_distance = std::max(result.max_distance, dist[e]);
            if (dist[e] <= target) continue;
            ++result.over_target;
            // A chord across a cut bend: its distance falls linearly with the length.
            for (int k = 0; k < 3; ++k) {
                const int v = F_(f, k);
                ratio[v] = std::min(ratio[v], at_bend[v] ? target / dist[e] : std::sqrt(target / dist[e]));
                coarse[v] = coarse[v] || at_bend[v];
            }
        }
    }
    for (int i = 0; i < groups; ++i) {
        result.max_distance = std::max(result.max_distance, distance_[i]);
        if (distance_[i] <= target) continue;
        ++result.over_target;
        if (i < n) {
            ratio[i] = std::min(ratio[i], std::sqrt(target / distance_[i]));
            continue;
        }
        // A chord's error shrinks with the square of the length, a cut bend only linearly.
        const bool bend = coarse_bend(i - n, coarse_cut);
        const double r = bend ? target / distance_[i] : std::sqrt(target / distance_[i]);
        for (int v : edges_[i - n]) {
            ratio[v] = std::min(ratio[v], r);
            coarse[v] = coarse[v] || bend;
        }
    }
    // The least factor is min_factor, but at a coarse bend lengths may shrink further, down to
    // kMinSizeTargets targets (and kMinCoarseFactor): there the base is the coarse reference's long edges.
    for (int i = 0; i < n; ++i) {
        if (!(ratio[i] < 1)) continue;
        const double floor =
            coarse[i] ? std::min(min_factor_, std::max(kMinCoarseFactor, kMinSizeTargets * target / base_[i]))
                      : min_factor_;
        factor_[i] = std::max(floor, factor_[i] * std::max(coarse[i] ? kMaxCoarseShrink : kMaxShrink, ratio[i]));
    }
    if (result.over_target > 0) grade();
    return result;
}

}  // namespace lwr
