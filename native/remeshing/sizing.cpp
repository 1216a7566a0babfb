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
// Margin of the search hint around the last distance of a sample, in local lengths.
constexpr double kHintMargin = 0.05;
// At most this fraction of the samples refine per call.
constexpr double kMaxOverFraction = 0.1;
// Samples closer than this fraction of the target are measured every kRecheckEvery-th call.
constexpr double kRecheck = 0.5;
constexpr int kRecheckEvery = 3;

Vec3 row(const Points& V, int i) { return V.row(i).transpose(); }

}  // namespace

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
    edges_.reserve(3 * F_.rows());
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = F_(f, k), b = F_(f, (k + 1) % 3);
            edges_.push_back({std::min(a, b), std::max(a, b)});
        }
    std::sort(edges_.begin(), edges_.end());
    edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
    edges_.shrink_to_fit();  // each edge was there twice
    adjacency_start_.assign(n + 1, 0);
    for (const auto& e : edges_) ++adjacency_start_[e[0] + 1], ++adjacency_start_[e[1] + 1];
    for (int i = 0; i < n; ++i) adjacency_start_[i + 1] += adjacency_start_[i];
    adjacency_.resize(adjacency_start_[n]);
    std::vector<int> fill(adjacency_start_.begin(), adjacency_start_.end() - 1);
    for (const auto& e : edges_) adjacency_[fill[e[0]]++] = e[1], adjacency_[fill[e[1]]++] = e[0];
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

void SizingField::scale_to_vertices(double count) {
    // The gradation term does not scale with the base: two rounds come close enough.
    for (int round = 0; round < 2; ++round) {
        const double expected = expected_vertices();
        if (!(expected > 0) || !(count > 0) || !std::isfinite(expected / count)) return;  // no area
        scale_base(std::sqrt(expected / count));
    }
}

void SizingField::scale_base(double s) {
    for (double& b : base_) b *= s;
    grade();
}

// size(i) = min over reference vertices j of base(j) factor(j) + gradation * path length(i, j):
// a shortest-path problem with every vertex a source (Dijkstra).
void SizingField::grade() {
    const int n = static_cast<int>(V_.rows());
    size_.resize(n);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (int i = 0; i < n; ++i) {
        size_[i] = std::max(min_size_, base_[i] * factor_[i]);
        queue.emplace(size_[i], i);
    }
    while (!queue.empty()) {
        const auto [s, i] = queue.top();
        queue.pop();
        if (s > size_[i]) continue;
        for (int k = adjacency_start_[i]; k < adjacency_start_[i + 1]; ++k) {
            const int j = adjacency_[k];
            const double candidate = s + gradation_ * (row(V_, i) - row(V_, j)).norm();
            if (candidate < size_[j]) {
                size_[j] = candidate;
                queue.emplace(candidate, j);
            }
        }
    }
}

ErrorSample SizingField::cap_by_error(const SurfaceMesh& mesh, double target, bool fixed_count) {
    const int n = static_cast<int>(V_.rows()), ne = static_cast<int>(edges_.size());
    const AabbTree current(mesh.points(), mesh.faces());
    if (distance_.empty()) distance_.assign(n + ne, -1.0);
    ++calls_;
    parallel_for(n + ne, [&](int i) {
        // Samples well within the target are measured every third call only: the mesh changes
        // little between iterations.
        if (distance_[i] >= 0 && distance_[i] < kRecheck * target && (i + calls_) % kRecheckEvery != 0) return;
        const int a = i < n ? i : edges_[i - n][0], b = i < n ? i : edges_[i - n][1];
        const Vec3 q = 0.5 * (row(V_, a) + row(V_, b));
        // The last distance, with a margin, prunes the search well (a miss only costs a second search).
        const double s = std::max(size_[a], size_[b]);
        const double hint = distance_[i] < 0 ? 0.25 * s * s : std::pow(2 * distance_[i] + kHintMargin * s, 2);
        distance_[i] = std::sqrt(current.closest_point(q, hint).sq_distance);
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
    std::vector<double> ratio(n, 1.0);  // per reference vertex: the smallest sqrt(target / distance)
    for (int i = 0; i < n + ne; ++i) {
        result.max_distance = std::max(result.max_distance, distance_[i]);
        if (distance_[i] <= target) continue;
        ++result.over_target;
        const double r = std::sqrt(target / distance_[i]);
        if (i < n)
            ratio[i] = std::min(ratio[i], r);
        else
            for (int v : edges_[i - n]) ratio[v] = std::min(ratio[v], r);
    }
    for (int i = 0; i < n; ++i)
        if (ratio[i] < 1) factor_[i] = std::max(min_factor_, factor_[i] * std::max(kMaxShrink, ratio[i]));
    if (result.over_target > 0) grade();
    return result;
}

}  // namespace lwr
