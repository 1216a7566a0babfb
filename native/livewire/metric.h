// The live-wire's anisotropic metric (Zhuang et al. 2014): moving along the favoured principal
// direction d0 costs 1/s of its length, everything else its Euclidean length, with
// s = 1 + lambda | |k1| - |k2| | in [1, alpha] (bounded anisotropy).
#pragma once

#include "curvature/curvature.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace lwr {

//! Which principal direction is cheap: "max" d0 = d1 (direction of k1), "min" d0 = d2.
enum class PrincipalDirection { Max, Min };

//! Per-vertex tensor M = d0 d0^T / s^2 + (I - d0 d0^T) = I - c d0 d0^T with c = 1 - 1/s^2,
//! stored as a = sqrt(c) d0 so that e^T M e = |e|^2 - (a . e)^2. (The paper leaves the normal
//! component free; giving it unit weight keeps steps that leave the tangent plane honest.)
//! An empty field is the isotropic metric M = I.
struct MetricField {
    std::vector<Vec3> a;
    bool isotropic() const { return a.empty(); }
};

//! The anisotropic field of one variant; lambda = (alpha - 1) / max_v | |k1| - |k2| | (zero when
//! the surface has no anisotropy anywhere, giving M = I).
//! \throw std::invalid_argument if alpha < 1 or is not finite.
MetricField anisotropic_metric(const Curvature& curvature, PrincipalDirection direction, double alpha = 10);

//! A point on the surface as the metric sees it: on vertex v0 (t = 0) or at (1 - t) v0 + t v1.
struct MetricSite {
    int v0 = 0, v1 = 0;
    double t = 0.0;
};

//! e^T M e with M interpolated linearly between the tensors a0 (at t = 0) and a1 (at t = 1),
//! each stored as in MetricField. The one formula of the metric, for any scalar type (the
//! live-wire's search evaluates it in float).
template <class Vector, class Scalar>
inline Scalar interpolated_squared_norm(const Vector& a0, const Vector& a1, Scalar t, const Vector& e) {
    const Scalar p0 = a0.dot(e), p1 = a1.dot(e);
    return e.squaredNorm() - (1 - t) * p0 * p0 - t * p1 * p1;
}

//! The step cost from the squared norms of the step at its two ends: 0.5 (|e|_{M_a} + |e|_{M_b}).
//! The forms are >= |e|^2 / alpha^2 up to rounding; the rounding is clamped.
template <class Scalar>
inline Scalar step_cost_of_squared_norms(Scalar qa, Scalar qb) {
    using std::max, std::sqrt;
    return Scalar(0.5) * (sqrt(max(Scalar(0), qa)) + sqrt(max(Scalar(0), qb)));
}

//! e^T M e with M interpolated linearly between the site's two vertices.
inline double metric_squared_norm(const MetricField& m, const MetricSite& s, const Vec3& e) {
    if (m.isotropic()) return e.squaredNorm();
    return interpolated_squared_norm(m.a[s.v0], m.a[s.v1], s.t, e);
}

//! Cost of the straight step e from site a to site b: 0.5 (|e|_{M_a} + |e|_{M_b}).
inline double step_cost(const MetricField& m, const MetricSite& a, const MetricSite& b, const Vec3& e) {
    return step_cost_of_squared_norms(metric_squared_norm(m, a, e), metric_squared_norm(m, b, e));
}

}  // namespace lwr
