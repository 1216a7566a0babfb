// The checks of the remeshing options: the one place each rule is written (the bindings only
// translate the exception).
#include "remeshing/remeshing.h"
#include "remeshing/small_angle_removal.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lwr {

namespace {

//! Throws "<owner>.<name> must be <rule>, got <value>" unless ok.
template <class T>
void require(bool ok, const char* owner, const char* name, const char* rule, T value) {
    if (ok) return;
    std::ostringstream s;
    s << owner << '.' << name << " must be " << rule << ", got " << value;
    throw std::invalid_argument(s.str());
}

//! 0 (the default) or a positive finite number.
bool zero_or_positive(double x) { return x >= 0 && std::isfinite(x); }

}  // namespace

void validate(const RemeshOptions& o) {
    const char* const R = "RemeshOptions";
    require(o.iterations >= 1 && o.iterations <= kMaxIterations, R, "iterations", "in [1, 1000]", o.iterations);
    require(zero_or_positive(o.target_edge_length), R, "target_edge_length", "positive (or 0 for the default)",
            o.target_edge_length);
    require(o.target_vertices >= 0 && o.target_vertices <= kMaxTargetVertices, R, "target_vertices",
            "in [1, 2e7] (or 0 for the default)", o.target_vertices);
    require(zero_or_positive(o.tolerance), R, "tolerance", "positive (or 0 for the default)", o.tolerance);
    require(zero_or_positive(o.min_edge_length), R, "min_edge_length", "positive (or 0 for the default)",
            o.min_edge_length);
    require(zero_or_positive(o.max_edge_length), R, "max_edge_length", "positive (or 0 for the default)",
            o.max_edge_length);
    require(!(o.min_edge_length > 0 && o.max_edge_length > 0 && o.min_edge_length > o.max_edge_length), R,
            "min_edge_length", "at most max_edge_length", o.min_edge_length);
    require(o.max_error >= 0, R, "max_error", "positive, 0 for the default or inf for none", o.max_error);
    require(o.feature_angle_deg >= 0 && o.feature_angle_deg < 180, R, "feature_angle_deg", "in [0, 180) degrees",
            o.feature_angle_deg);
}

void validate(const SmallAngleOptions& o) {
    const char* const S = "SmallAngleOptions";
    require(o.min_angle_deg > 0 && o.min_angle_deg < 60, S, "min_angle_deg", "in (0, 60) degrees", o.min_angle_deg);
    require(o.max_angle_deg > 60 && o.max_angle_deg <= 180, S, "max_angle_deg", "in (60, 180] degrees",
            o.max_angle_deg);
    require(o.max_error >= 0, S, "max_error", "positive, 0 for the default or inf for none", o.max_error);
    require(o.max_passes >= 1, S, "max_passes", "at least 1", o.max_passes);
    require(o.quality_sweeps >= 0 && o.quality_sweeps <= kMaxQualitySweeps, S, "quality_sweeps", "in [0, 100]",
            o.quality_sweeps);
}

}  // namespace lwr
