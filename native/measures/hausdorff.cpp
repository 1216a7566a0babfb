#include "measures/hausdorff.h"

#include "measures/quality.h"
#include "mesh/parallel.h"
#include "spatial/aabb_tree.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace lwr {
namespace {

// With a spacing, at most this many samples more per mesh inside faces and as many along edges
// (beyond them the spacing grows).
constexpr double kMaxSpacingSamples = 2e6;
// Edge points lie this fraction of the face spacing apart: the distance may peak on an edge (an
// input crease that the other mesh rounds, an input notch that it spans), a ridge that samples
// beside it read lower by their offset.
constexpr double kEdgeSpacingShare = 0.25;
constexpr size_t kBlock = 256;       // consecutive samples that share one pruning chain
constexpr int kParallelBlocks = 78;  // blocks (about 20000 samples) worth a further thread
constexpr int kProgressSlices = 20;  // progress reports per direction

// What to sample on one mesh. Samples are generated on the fly, so memory stays O(faces).
struct Sampling {
    std::vector<int> vertices;               // vertices used by some face
    std::vector<std::pair<int, int>> edges;  // each undirected edge once
    std::vector<int> edge_samples;           // points per edge, evenly inside it (1: its midpoint)
    std::vector<int> face_samples;           // interior samples per face
    size_t sample_count = 0;

    size_t item_count() const { return vertices.size() + edges.size() + face_samples.size(); }
};

// spacing: 0, or the distance (not a fraction) that samples keep at most from each other.
Sampling make_sampling(const Points& V, const Faces& F, double spacing) {
    Sampling s;
    std::vector<char> used(V.rows(), 0);
    s.edges.reserve(3 * F.rows());
    std::vector<double> area(F.rows());
    double total_area = 0;
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const int a = F(t, k), b = F(t, (k + 1) % 3);
            used[a] = 1;
            s.edges.emplace_back(std::min(a, b), std::max(a, b));
        }
        const Vec3 a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
        area[t] = 0.5 * (b - a).cross(c - a).norm();
        total_area += area[t];
    }
    std::sort(s.edges.begin(), s.edges.end());
    s.edges.erase(std::unique(s.edges.begin(), s.edges.end()), s.edges.end());
    for (Eigen::Index i = 0; i < V.rows(); ++i)
        if (used[i]) s.vertices.push_back(static_cast<int>(i));

    const double fixed = double(s.vertices.size() + s.edges.size());
    const double budget = std::max(0.0, 10.0 * double(F.rows()) - fixed);
    s.sample_count = s.vertices.size() + s.edges.size();
    s.edge_samples.assign(s.edges.size(), 1);
    double cell = std::numeric_limits<double>::infinity();  // area with at least one face sample
    if (spacing > 0) {
        double length = 0;
        for (const auto& [a, b] : s.edges) length += (V.row(a) - V.row(b)).norm();
        const double step = std::max(kEdgeSpacingShare * spacing, length / kMaxSpacingSamples);
        for (size_t e = 0; e < s.edges.size(); ++e) {
            const auto [a, b] = s.edges[e];
            // With its ends sampled, k points inside an edge leave gaps of length / (k + 1).
            s.edge_samples[e] = std::max(1, static_cast<int>(std::ceil((V.row(a) - V.row(b)).norm() / step)) - 1);
            s.sample_count += s.edge_samples[e] - 1;
        }
        // A hexagonal cell's area at that spacing.
        cell = std::max(std::sqrt(3.0) / 2 * spacing * spacing, total_area / kMaxSpacingSamples);
    }
    // Error diffusion spreads the budget by area while keeping the total exact and deterministic.
    s.face_samples.resize(F.rows(), 0);
    double carry = 0;
    for (Eigen::Index t = 0; t < F.rows() && total_area > 0; ++t) {
        carry += budget * area[t] / total_area;
        const int k = static_cast<int>(std::floor(carry));
        carry -= k;
        s.face_samples[t] = std::max(k, static_cast<int>(std::floor(area[t] / cell)));
        s.sample_count += s.face_samples[t];
    }
    return s;
}

// Sample i of a face from the R2 sequence (Roberts 2018), folded from the unit square into the triangle.
Vec3 face_sample(const Vec3& a, const Vec3& b, const Vec3& c, int i) {
    constexpr double g = 1.32471795724474602596;  // plastic number
    const double n = i + 1;
    double u = 0.5 + n / g, v = 0.5 + n / (g * g);
    u -= std::floor(u);
    v -= std::floor(v);
    if (u + v > 1) {
        u = 1 - u;
        v = 1 - v;
    }
    return a + u * (b - a) + v * (c - a);
}

// Largest distance from the samples of (V, F) to the mesh of `tree`; `report(share done)` after
// each slice of the blocks (at most kProgressSlices).
double one_sided(const Points& V, const Faces& F, const Sampling& s, const AabbTree& tree,
                 const std::function<void(double)>& report) {
    const size_t items = s.item_count(), nv = s.vertices.size(), ne = s.edges.size();
    const int blocks = static_cast<int>((items + kBlock - 1) / kBlock);
    std::vector<double> block_max_sq(blocks, 0.0);
    const auto run_block = [&](int block) {
        double max_sq = 0;
        const size_t begin = static_cast<size_t>(block) * kBlock;
        const size_t end = std::min(items, begin + kBlock);
        // Consecutive samples are close, so d(prev) + |q - prev| bounds d(q) and prunes the search.
        bool have_prev = false;
        Vec3 prev = Vec3::Zero();
        double prev_d = 0;
        const auto visit = [&](const Vec3& q) {
            ClosestPoint hit;
            if (have_prev) {
                const double bound = prev_d + (q - prev).norm();
                hit = tree.closest_point(q, bound * bound * (1 + 1e-9));
            } else {
                hit = tree.closest_point(q);
            }
            have_prev = true;
            prev = q;
            prev_d = std::sqrt(hit.sq_distance);
            max_sq = std::max(max_sq, hit.sq_distance);
        };
        for (size_t item = begin; item < end; ++item) {
            if (item < nv) {
                visit(V.row(s.vertices[item]));
            } else if (item < nv + ne) {
                const auto [a, b] = s.edges[item - nv];
                const int k = s.edge_samples[item - nv];
                for (int j = 1; j <= k; ++j)
                    visit((V.row(a) + static_cast<double>(j) / (k + 1) * (V.row(b) - V.row(a))).transpose());
            } else {
                const Eigen::Index t = static_cast<Eigen::Index>(item - nv - ne);
                const Vec3 a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
                for (int i = 0; i < s.face_samples[t]; ++i) visit(face_sample(a, b, c, i));
            }
        }
        block_max_sq[block] = max_sq;
    };
    // Each slice keeps enough blocks for every thread.
    const int slices = std::clamp(blocks / (kParallelBlocks * max_threads()), 1, kProgressSlices);
    for (int slice = 0; slice < slices; ++slice) {
        const int first = static_cast<int>(static_cast<long long>(blocks) * slice / slices);
        const int last = static_cast<int>(static_cast<long long>(blocks) * (slice + 1) / slices);
        parallel_for(
            last - first, [&](int k) { run_block(first + k); }, kParallelBlocks);
        report(static_cast<double>(last) / blocks);
    }
    return blocks ? std::sqrt(*std::max_element(block_max_sq.begin(), block_max_sq.end())) : 0.0;
}

}  // namespace

double hausdorff_distance(const Points& V1, const Faces& F1, const Points& V2, const Faces& F2,
                          const Progress& progress, double spacing) {
    if (!(spacing >= 0)) throw std::invalid_argument("hausdorff_distance: spacing must be a number >= 0");
    report_progress(progress, 0);
    // The trees check both meshes before anything is sampled.
    const AabbTree tree1(V1, F1), tree2(V2, F2);
    const double step = spacing * std::max(bounding_box_diagonal(V1), bounding_box_diagonal(V2));
    // The trees take about a tenth of the time, each direction about half the rest.
    report_progress(progress, 0.1);
    const double d12 = one_sided(V1, F1, make_sampling(V1, F1, step), tree2,
                                 [&](double t) { report_progress(progress, 0.1 + 0.45 * t); });
    const double d21 = one_sided(V2, F2, make_sampling(V2, F2, step), tree1,
                                 [&](double t) { report_progress(progress, 0.55 + 0.45 * t); });
    report_progress(progress, 1);
    return std::max(d12, d21);
}

double hausdorff_percent(const Points& V1, const Faces& F1, const Points& V2, const Faces& F2, const Progress& progress,
                         double spacing) {
    const double d = hausdorff_distance(V1, F1, V2, F2, progress, spacing);
    const double diagonal = bounding_box_diagonal(V1);
    if (!(diagonal > 0))
        throw std::invalid_argument("hausdorff_percent: the first mesh's bounding box has zero diagonal");
    return 100.0 * d / diagonal;
}

}  // namespace lwr
