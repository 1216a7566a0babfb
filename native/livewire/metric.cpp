#include "livewire/metric.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lwr {

namespace {

double anisotropy(const Curvature& c, int v) { return std::abs(std::abs(c.k1[v]) - std::abs(c.k2[v])); }

}  // namespace

MetricField anisotropic_metric(const Curvature& curvature, PrincipalDirection direction, double alpha) {
    if (!std::isfinite(alpha) || alpha < 1)
        throw std::invalid_argument("anisotropic_metric: alpha must be a finite number >= 1, got " +
                                    std::to_string(alpha));
    const int n = static_cast<int>(curvature.k1.size());
    double max_anisotropy = 0;
    for (int v = 0; v < n; ++v) max_anisotropy = std::max(max_anisotropy, anisotropy(curvature, v));
    const double lambda = max_anisotropy > 0 ? (alpha - 1) / max_anisotropy : 0.0;
    const std::vector<Vec3>& d0 = direction == PrincipalDirection::Max ? curvature.d1 : curvature.d2;
    MetricField m;
    m.a.resize(n);
    for (int v = 0; v < n; ++v) {
        const double s = 1 + lambda * anisotropy(curvature, v);
        m.a[v] = std::sqrt(1 - 1 / (s * s)) * d0[v];
    }
    return m;
}

}  // namespace lwr
