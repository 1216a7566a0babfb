#include "mesh/repair.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace lwr {

int split_nonmanifold_vertices(Points& V, Faces& F) {
    const long nv = V.rows(), nf = F.rows();
    for (long f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k)
            if (F(f, k) < 0 || F(f, k) >= nv)
                throw std::invalid_argument("split_nonmanifold_vertices: face " + std::to_string(f) +
                                            " has vertex index " + std::to_string(F(f, k)) +
                                            " out of range");
    // Corner 3f + k is vertex F(f, k) in face f; corners of one vertex joined through a shared
    // manifold edge belong to one fan (union-find).
    std::vector<long> parent(3 * nf);
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](long c) {
        while (parent[c] != c) c = parent[c] = parent[parent[c]];
        return c;
    };
    const auto corner_of = [&](long f, int v) {
        for (int k = 0; k < 3; ++k)
            if (F(f, k) == v) return 3 * f + k;
        return -1L;
    };
    std::vector<std::array<long, 3>> edges;  // (low vertex, high vertex, face)
    edges.reserve(3 * nf);
    for (long f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const long a = F(f, k), b = F(f, (k + 1) % 3);
            edges.push_back({std::min(a, b), std::max(a, b), f});
        }
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; i < edges.size();) {
        size_t j = i + 1;
        while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
        // Faces around an edge join one fan; around an edge of more than two faces too, so
        // that such an edge stays as it is, for the mesh check to name.
        for (size_t k = i + 1; k < j; ++k)
            for (int end : {0, 1}) {
                const int v = static_cast<int>(edges[i][end]);
                const long c0 = corner_of(edges[i][2], v), c1 = corner_of(edges[k][2], v);
                if (c0 >= 0 && c1 >= 0) parent[find(c0)] = find(c1);
            }
        i = j;
    }
    // The first fan met at a vertex keeps it; corners of any other fan move to a copy.
    std::vector<long> fan_of_vertex(nv, -1);
    std::vector<long> copy_of_fan(3 * nf, -1);
    std::vector<int> copied;  // source vertex of each copy
    for (long c = 0; c < 3 * nf; ++c) {
        const int v = F(c / 3, c % 3);
        const long fan = find(c);
        if (fan_of_vertex[v] < 0) fan_of_vertex[v] = fan;
        if (fan == fan_of_vertex[v]) continue;
        if (copy_of_fan[fan] < 0) {
            copy_of_fan[fan] = nv + static_cast<long>(copied.size());
            copied.push_back(v);
        }
        F(c / 3, c % 3) = static_cast<int>(copy_of_fan[fan]);
    }
    if (!copied.empty()) {
        V.conservativeResize(nv + static_cast<long>(copied.size()), 3);
        for (size_t i = 0; i < copied.size(); ++i) V.row(nv + static_cast<long>(i)) = V.row(copied[i]);
    }
    return static_cast<int>(copied.size());
}

}  // namespace lwr
