#include "mesh/primitives.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace lwr {

namespace {

MeshArrays from_lists(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& tris) {
    MeshArrays m;
    m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
    for (size_t i = 0; i < points.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = points[i];
    m.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
    for (size_t i = 0; i < tris.size(); ++i)
        m.F.row(static_cast<Eigen::Index>(i)) << tris[i][0], tris[i][1], tris[i][2];
    return m;
}

// Grid of (n+1) x (m+1) points from a parametrisation; wrap_u/wrap_v glue opposite sides.
template <class Param>
MeshArrays param_grid(int n, int m, bool wrap_u, bool wrap_v, Param param) {
    const int nu = wrap_u ? n : n + 1, nvv = wrap_v ? m : m + 1;
    std::vector<Vec3> pts;
    for (int j = 0; j < nvv; ++j)
        for (int i = 0; i < nu; ++i) pts.push_back(param(double(i) / n, double(j) / m));
    auto id = [&](int i, int j) { return (j % nvv) * nu + (i % nu); };
    std::vector<std::array<int, 3>> tris;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            // Alternate diagonals so the grid has no preferred direction.
            if ((i + j) % 2 == 0) {
                tris.push_back({a, b, c});
                tris.push_back({a, c, d});
            } else {
                tris.push_back({a, b, d});
                tris.push_back({b, c, d});
            }
        }
    return from_lists(pts, tris);
}

MeshArrays subdivide_once(const MeshArrays& mesh);

// Sizes are checked before anything is allocated, so a typo cannot exhaust the memory.
void require_size(const char* who, double faces) {
    if (!(faces <= kMaxPrimitiveFaces))
        throw std::invalid_argument(std::string(who) + ": would make " + std::to_string(faces) + " faces, more than " +
                                    std::to_string(kMaxPrimitiveFaces));
}

bool finite_positive(double x) { return x > 0 && std::isfinite(x); }

}  // namespace

MeshArrays subdivide_midpoint(const MeshArrays& mesh, int times) {
    if (times < 0 || times > 16) throw std::invalid_argument("subdivide: times must be in 0..16");
    require_size("subdivide", static_cast<double>(mesh.F.rows()) * std::pow(4.0, times));
    const int n = static_cast<int>(mesh.V.rows());
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            if (mesh.F(f, k) < 0 || mesh.F(f, k) >= n)
                throw std::invalid_argument("subdivide: face " + std::to_string(f) + " has vertex index " +
                                            std::to_string(mesh.F(f, k)) + " out of range");
    MeshArrays m = mesh;
    for (int i = 0; i < times; ++i) m = subdivide_once(m);
    return m;
}

namespace {

MeshArrays subdivide_once(const MeshArrays& mesh) {
    std::vector<Vec3> pts;
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) pts.push_back(mesh.V.row(i));
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        pts.push_back(0.5 * (pts[a] + pts[b]));
        return mid[key] = static_cast<int>(pts.size()) - 1;
    };
    std::vector<std::array<int, 3>> tris;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
        const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
        const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        tris.push_back({a, ab, ca});
        tris.push_back({ab, b, bc});
        tris.push_back({ca, bc, c});
        tris.push_back({ab, bc, ca});
    }
    return from_lists(pts, tris);
}

}  // namespace

MeshArrays icosphere(int level) {
    if (level < 0 || level > 8) throw std::invalid_argument("icosphere: level must be in 0..8");
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vec3> pts = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    const std::vector<std::array<int, 3>> tris = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                  {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                  {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                  {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    MeshArrays m = from_lists(pts, tris);
    m = subdivide_midpoint(m, level);
    m.V.rowwise().normalize();
    return m;
}

MeshArrays torus(double R, double r, int n, int m) {
    if (n < 3 || m < 3 || !(R > r) || !finite_positive(r) || !std::isfinite(R))
        throw std::invalid_argument("torus: need finite R > r > 0, n, m >= 3");
    require_size("torus", 2.0 * n * m);
    return param_grid(n, m, true, true, [&](double u, double v) {
        const double a = 2 * M_PI * u, b = 2 * M_PI * v;
        return Vec3((R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b));
    });
}

MeshArrays cylinder(double r, double h, int n_around, int n_up) {
    if (n_around < 3 || n_up < 1 || !finite_positive(r) || !finite_positive(h))
        throw std::invalid_argument("cylinder: need finite r, h > 0, n_around >= 3, n_up >= 1");
    require_size("cylinder", 2.0 * n_around * n_up);
    return param_grid(n_around, n_up, true, false, [&](double u, double v) {
        const double a = 2 * M_PI * u;
        return Vec3(r * std::cos(a), r * std::sin(a), h * v);
    });
}

MeshArrays grid(int nx, int ny) {
    if (nx < 1 || ny < 1) throw std::invalid_argument("grid: need at least one cell");
    require_size("grid", 2.0 * nx * ny);
    return param_grid(nx, ny, false, false, [](double u, double v) { return Vec3(u, v, 0); });
}

MeshArrays box(int n) {
    if (n < 1) throw std::invalid_argument("box: need at least one cell per side");
    require_size("box", 12.0 * n * n);
    // Points on the cube surface, shared between sides by exact position.
    std::map<std::array<long, 3>, int> index;
    std::vector<Vec3> pts;
    auto point = [&](const Vec3& p) {
        const std::array<long, 3> key = {std::lround(p.x() * n), std::lround(p.y() * n), std::lround(p.z() * n)};
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        pts.push_back(p);
        return index[key] = static_cast<int>(pts.size()) - 1;
    };
    std::vector<std::array<int, 3>> tris;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    auto at = [&](int a, int b) {
                        Vec3 p;
                        p[axis] = sign;
                        p[u] = -1.0 + 2.0 * a / n;
                        p[v] = -1.0 + 2.0 * b / n;
                        return point(p);
                    };
                    int q[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
                    if (sign < 0) std::swap(q[1], q[3]);  // keep outward orientation
                    tris.push_back({q[0], q[1], q[2]});
                    tris.push_back({q[0], q[2], q[3]});
                }
        }
    return from_lists(pts, tris);
}

}  // namespace lwr
