// The section-loop curve of the tests and benchmarks: control vertices on a plane's section of a
// mesh, found from the mesh alone, so that every mesh gets a curve without a hand-picked one.
#pragma once

#include "mesh/types.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace lwr::test {

//! The bench's curve rule (bench/pipeline_table.py section_controls, the same steps in the same
//! order): the plane across bounding-box axis `axis` (-1: the longest) at `fraction` of its
//! length, the section loop from the crossed edge nearest the box's axis point, `count` control
//! vertices spread along it, each the end of its crossed edge nearer the plane.
inline std::vector<int> section_controls(const Points& V, const Faces& F, int count = 6, double fraction = 0.75,
                                         int axis = -1) {
    const Vec3 lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
    if (axis < 0) (hi - lo).maxCoeff(&axis);
    const double level = lo[axis] + fraction * (hi[axis] - lo[axis]);
    auto above = [&](int v) { return V(v, axis) > level; };
    std::map<std::pair<int, int>, int> crossing;
    std::vector<std::pair<int, int>> keys;
    std::vector<std::vector<int>> adjacency;
    for (int f = 0; f < F.rows(); ++f) {
        std::vector<int> ids;
        for (int i = 0; i < 3; ++i) {
            const int a = F(f, i), b = F(f, (i + 1) % 3);
            if (above(a) == above(b)) continue;
            const auto key = std::minmax(a, b);
            auto [it, fresh] = crossing.emplace(key, static_cast<int>(keys.size()));
            if (fresh) keys.push_back(key), adjacency.emplace_back();
            ids.push_back(it->second);
        }
        if (ids.size() != 2) continue;
        adjacency[ids[0]].push_back(ids[1]);
        adjacency[ids[1]].push_back(ids[0]);
    }
    if (keys.empty()) throw std::logic_error("section_controls: the plane misses the mesh");
    Vec3 centre = 0.5 * (lo + hi);
    centre[axis] = level;
    auto point = [&](int k) { return Vec3(0.5 * (V.row(keys[k].first) + V.row(keys[k].second)).transpose()); };
    int start = 0;
    for (int k = 1; k < static_cast<int>(keys.size()); ++k)
        if ((point(k) - centre).squaredNorm() < (point(start) - centre).squaredNorm()) start = k;
    std::vector<int> loop = {start};
    for (int previous = -1, current = start;;) {
        int next = -1;
        for (int j : adjacency[current])
            if (j != previous) {
                next = j;
                break;
            }
        if (next < 0 || next == start || loop.size() > keys.size()) break;
        previous = current;
        current = next;
        loop.push_back(current);
    }
    std::vector<int> controls;
    for (int i = 0; i < count; ++i) {
        const auto [a, b] = keys[loop[i * loop.size() / count]];
        const int v = std::abs(V(a, axis) - level) < std::abs(V(b, axis) - level) ? a : b;
        if (std::find(controls.begin(), controls.end(), v) == controls.end()) controls.push_back(v);
    }
    return controls;
}

}  // namespace lwr::test
