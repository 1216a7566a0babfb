#include "mesh/polygon.h"

#include <Eigen/Geometry>

#include <cmath>

namespace lwr {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Twice the signed area of the corner (a, b, c): positive when it turns counter-clockwise.
double turn(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - b); }

// p inside the triangle (a, b, c), counter-clockwise, or on its border.
bool inside(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    return turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0;
}

std::vector<std::array<int, 3>> fan(int n) {
    std::vector<std::array<int, 3>> out;
    for (int k = 1; k + 1 < n; ++k) out.push_back({0, k, k + 1});
    return out;
}

}  // namespace

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec3>& corners) {
    const int n = static_cast<int>(corners.size());
    if (n <= 3) return fan(n);
    // Newell's normal: the polygon's area vector, whatever its shape.
    Vec3 normal = Vec3::Zero();
    for (int i = 0; i < n; ++i) normal += corners[i].cross(corners[(i + 1) % n]);
    const double area2 = normal.norm();
    double extent = 0;
    for (const Vec3& p : corners) extent = std::max(extent, (p - corners[0]).norm());
    if (!(area2 > 1e-12 * extent * extent)) return fan(n);
    normal /= area2;
    // A basis of the plane with u x v = normal, so the polygon runs counter-clockwise in it.
    const Vec3 u = normal.unitOrthogonal(), v = normal.cross(u);
    std::vector<Vec2> p(n);
    for (int i = 0; i < n; ++i) p[i] = {(corners[i] - corners[0]).dot(u), (corners[i] - corners[0]).dot(v)};

    bool convex = true;
    for (int i = 0; i < n && convex; ++i) convex = turn(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) >= 0;
    if (convex) return fan(n);

    // Ear clipping: cut off a convex corner whose triangle holds no other corner, until three
    // are left. A corner equal in position to the ear's own corners does not block it.
    std::vector<int> left(n);
    for (int i = 0; i < n; ++i) left[i] = i;
    std::vector<std::array<int, 3>> out;
    int at = 0;
    while (left.size() > 3) {
        const int m = static_cast<int>(left.size());
        int ear = -1, flattest = -1;
        double flattest_turn = -INFINITY;
        for (int step = 0; step < m && ear < 0; ++step) {
            const int k = (at + step) % m;
            const int a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
            const double t = turn(p[a], p[b], p[c]);
            if (t > flattest_turn) flattest_turn = t, flattest = k;
            if (t <= 0) continue;
            bool blocked = false;
            for (int j = 0; j < m && !blocked; ++j) {
                const int q = left[j];
                if (q == a || q == b || q == c || p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
                blocked = inside(p[q], p[a], p[b], p[c]);
            }
            if (!blocked) ear = k;
        }
        // A self-touching polygon may have no clean ear: cut its most convex corner.
        if (ear < 0) ear = flattest;
        out.push_back({left[(ear + m - 1) % m], left[ear], left[(ear + 1) % m]});
        left.erase(left.begin() + ear);
        at = ear % static_cast<int>(left.size());
    }
    out.push_back({left[0], left[1], left[2]});
    return out;
}

}  // namespace lwr
