#include "mesh/orientation.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace lwr {

namespace {

struct Side {
    long long key;  //!< undirected edge (min * n + max)
    int face;
    bool forward;  //!< the face runs the edge from min to max
};

}  // namespace

OrientReport orient_faces(Faces& F, int n_vertices) {
    const int m = static_cast<int>(F.rows());
    std::vector<Side> sides;
    sides.reserve(3 * static_cast<size_t>(m));
    for (int f = 0; f < m; ++f) {
        for (int i = 0; i < 3; ++i) {
            const int a = F(f, i), b = F(f, (i + 1) % 3);
            if (a < 0 || a >= n_vertices)
                throw std::invalid_argument("orient_faces: face " + std::to_string(f) + ": vertex index " +
                                            std::to_string(a) + " out of range (" + std::to_string(n_vertices) +
                                            " vertices)");
            if (a == b)
                throw std::invalid_argument("orient_faces: degenerate face " + std::to_string(f) +
                                            ": repeats a vertex");
            const long long lo = std::min(a, b), hi = std::max(a, b);
            sides.push_back({lo * n_vertices + hi, f, a < b});
        }
    }
    std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) { return x.key < y.key; });

    // Per face, its neighbours across edges and whether the two run the edge the same way.
    std::vector<std::vector<std::pair<int, bool>>> links(m);
    for (size_t i = 0; i < sides.size();) {
        size_t j = i + 1;
        while (j < sides.size() && sides[j].key == sides[i].key) ++j;
        if (j - i > 2) {
            const long long a = sides[i].key / n_vertices, b = sides[i].key % n_vertices;
            throw std::invalid_argument("orient_faces: edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                        ") is shared by " + std::to_string(j - i) +
                                        " faces: non-manifold, no orientation exists");
        }
        if (j - i == 2) {
            const bool same = sides[i].forward == sides[i + 1].forward;
            links[sides[i].face].push_back({sides[i + 1].face, same});
            links[sides[i + 1].face].push_back({sides[i].face, same});
        }
        i = j;
    }

    // Flood fill each part: flip[f] says whether f must be reversed relative to the part's seed.
    OrientReport report;
    std::vector<int> flip(m, -1), part, stack;
    for (int seed = 0; seed < m; ++seed) {
        if (flip[seed] >= 0) continue;
        ++report.parts;
        flip[seed] = 0;
        part.assign(1, seed);
        stack.assign(1, seed);
        while (!stack.empty()) {
            const int f = stack.back();
            stack.pop_back();
            for (const auto& [g, same] : links[f]) {
                const int want = flip[f] ^ static_cast<int>(same);
                if (flip[g] < 0) {
                    flip[g] = want;
                    part.push_back(g);
                    stack.push_back(g);
                } else if (flip[g] != want) {
                    throw std::invalid_argument("orient_faces: the part holding face " + std::to_string(seed) +
                                                " is not orientable (a Moebius strip): faces " + std::to_string(f) +
                                                " and " + std::to_string(g) + " cannot agree");
                }
            }
        }
        // Keep the orientation of the majority: reverse whichever set is smaller.
        const auto reversed = std::count_if(part.begin(), part.end(), [&](int f) { return flip[f] == 1; });
        const int reverse_value = 2 * reversed <= static_cast<long>(part.size()) ? 1 : 0;
        for (int f : part) {
            if (flip[f] != reverse_value) continue;
            std::swap(F(f, 1), F(f, 2));
            ++report.flipped;
        }
    }
    return report;
}

}  // namespace lwr
