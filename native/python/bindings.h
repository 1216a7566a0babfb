#pragma once

#include <pybind11/pybind11.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace lwr {
struct RemeshReport;
struct SmallAngleReport;
struct SegmentRemeshReport;
}  // namespace lwr

namespace lwr::python {

//! Sets d[key] = value for each (key, value) pair of the arguments.
inline void put(pybind11::dict&) {}
template <class T, class... Rest>
void put(pybind11::dict& d, const char* key, const T& value, const Rest&... rest) {
    d[key] = value;
    put(d, rest...);
}

//! The value of \p choices named \p name; else std::invalid_argument "<what> must be 'a' or
//! 'b', got 'name'".
template <class Enum>
Enum parse_choice(const std::string& name, std::initializer_list<std::pair<const char*, Enum>> choices,
                  const std::string& what) {
    std::string names;
    for (const auto& [text, value] : choices) {
        if (name == text) return value;
        names += std::string(names.empty() ? "'" : "' or '") + text;
    }
    throw std::invalid_argument(what + " must be " + names + "', got '" + name + "'");
}

//! Each report as a Python dict, one key per field: the one conversion every binding that
//! returns the report uses (a new field is one more key here).
pybind11::dict to_dict(const RemeshReport& report);
pybind11::dict to_dict(const SmallAngleReport& report);
//! RAR's keys, "small_angles" (phase 2's dict), "degenerate_removed", "degenerate_left", "seconds".
pybind11::dict to_dict(const SegmentRemeshReport& report);

//! Keyword arguments onto options objects (core.RemeshOptions, core.SmallAngleOptions): each
//! is set on every target with that field (feature_angle, min_angle, max_angle name the *_deg
//! fields; None leaves the field as it is). An unknown name is a TypeError naming \p function.
//! The values are checked where the options are used (validate() in the core).
void apply_kwargs(const pybind11::kwargs& kwargs, std::initializer_list<pybind11::object> targets,
                  const char* function);

void bind_options(pybind11::module_& m);

void bind_mesh(pybind11::module_& m);
void bind_measures(pybind11::module_& m);
void bind_io(pybind11::module_& m);
void bind_livewire(pybind11::module_& m);
void bind_spatial(pybind11::module_& m);
void bind_segmentation(pybind11::module_& m);
void bind_small_angles(pybind11::module_& m);
void bind_remeshing(pybind11::module_& m);

}  // namespace lwr::python
