// The options objects of the remeshing entry points (core.RemeshOptions, core.SmallAngleOptions),
// their keyword-argument form, and the report dicts. The checks stay in the core (validate()).
#include "python/arrays.h"
#include "python/bindings.h"
#include "remeshing/remeshing.h"
#include "remeshing/segment_remeshing.h"
#include "remeshing/small_angle_removal.h"

#include <string>
#include <vector>

namespace lwr::python {

namespace {

const char* mode_name(RemeshOptions::Mode mode) {
    return mode == RemeshOptions::Mode::Adaptive ? "adaptive" : "uniform";
}

RemeshOptions::Mode parse_mode(const std::string& name) {
    return parse_choice<RemeshOptions::Mode>(
        name, {{"uniform", RemeshOptions::Mode::Uniform}, {"adaptive", RemeshOptions::Mode::Adaptive}},
        "RemeshOptions.mode");
}

//! The short keyword names the functions took before the options objects (and still take).
std::string field_name(const std::string& key) {
    if (key == "feature_angle" || key == "min_angle" || key == "max_angle") return key + "_deg";
    return key;
}

//! Binds each (name, member) pair as a read/write field and appends its name to \p names.
template <class Class>
void def_fields(Class&, std::vector<const char*>&) {}
template <class Class, class Member, class... Rest>
void def_fields(Class& cls, std::vector<const char*>& names, const char* name, Member member, const Rest&... rest) {
    cls.def_readwrite(name, member);
    names.push_back(name);
    def_fields(cls, names, rest...);
}

//! "Name(field=value, ...)" with the fields in the order given.
template <class Class>
void def_repr(Class& cls, const char* name, std::vector<const char*> fields) {
    cls.def("__repr__", [name, fields](const py::object& self) {
        std::string s = std::string(name) + "(";
        for (size_t i = 0; i < fields.size(); ++i)
            s += std::string(i ? ", " : "") + fields[i] + "=" + std::string(py::repr(self.attr(fields[i])));
        return s + ")";
    });
}

//! Options(**fields): the defaults with the given fields set, as apply_kwargs() sets them.
template <class Options>
auto init_from_kwargs(const char* name) {
    return py::init([name](const py::kwargs& kwargs) {
        py::object o = py::cast(Options{});
        apply_kwargs(kwargs, {o}, name);
        return o.cast<Options>();
    });
}

}  // namespace

void apply_kwargs(const py::kwargs& kwargs, std::initializer_list<py::object> targets, const char* function) {
    for (const auto& [k, value] : kwargs) {
        const std::string key = field_name(k.cast<std::string>());
        bool known = false;
        for (const py::object& target : targets) {
            if (!py::hasattr(target, key.c_str())) continue;
            known = true;
            // None: the option's default; a value the field cannot hold is pybind11's TypeError
            if (!value.is_none()) target.attr(key.c_str()) = value;
        }
        if (!known)
            throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" +
                                 k.cast<std::string>() + "'");
    }
}

py::dict to_dict(const RemeshReport& r) {
    py::dict d;
    put(d, "iterations_done", r.iterations_done, "target_edge_length", r.target_edge_length, "tolerance", r.tolerance);
    put(d, "min_edge_length", r.min_edge_length, "max_edge_length", r.max_edge_length);
    put(d, "input_vertices", r.input_vertices, "output_vertices", r.output_vertices, "vertex_goal", r.vertex_goal);
    put(d, "constrained_edges", r.constrained_edges, "fixed_vertices", r.fixed_vertices);
    put(d, "rar_min_angle", r.min_angle, "rar_seconds", r.seconds);
    put(d, "max_error", r.max_error, "rar_measured_error", r.measured_error, "rar_samples_over_target",
        r.samples_over_target, "rar_vertex_cap_reached", r.vertex_cap_reached);
    return d;
}

py::dict to_dict(const SmallAngleReport& r) {
    py::dict d;
    put(d, "bad_before", r.bad_before, "bad_after", r.bad_after, "pinned_after", r.pinned_after);
    put(d, "wide_before", r.wide_before, "wide_after", r.wide_after, "min_angle_before", r.min_angle_before,
        "min_angle_after", r.min_angle_after);
    put(d, "collapses", r.collapses, "flips", r.flips, "splits", r.splits, "relocations", r.relocations);
    put(d, "quality_moves", r.quality_moves, "quality_seconds", r.quality_seconds);
    put(d, "attempts_exhausted", r.attempts_exhausted, "passes", r.passes, "seconds", r.seconds);
    return d;
}

py::dict to_dict(const SegmentRemeshReport& r) {
    py::dict d = to_dict(r.remesh);
    put(d, "boundary_edges", r.boundary_edges, "kept_corners", r.kept_corners, "kept_creases", r.kept_creases, "welded",
        r.welded);
    put(d, "small_angles", to_dict(r.angles), "degenerate_removed", r.degenerate.removed, "degenerate_left",
        r.degenerate.left, "seconds", r.seconds);
    return d;
}

void bind_options(py::module_& m) {
    // The defaults, so that front ends show the core's values instead of copies of them.
    m.attr("DEFAULT_MIN_ANGLE") = kDefaultMinAngleDeg;
    m.attr("DEFAULT_MAX_ANGLE") = kDefaultMaxAngleDeg;
    m.attr("DEFAULT_CREASE_ANGLE") = kDefaultCreaseAngleDeg;
    m.attr("DEFAULT_MAX_ERROR_FRACTION") = kDefaultMaxErrorFraction;
    m.attr("DEFAULT_ITERATIONS") = kDefaultIterations;

    py::class_<RemeshOptions> rar(
        m, "RemeshOptions",
        "Options of RAR (phase 1), after Dunyach et al. 2013. 0 in a length, tolerance or\n"
        "max_error means the default (see remeshing.h); max_error=inf turns the error control off.\n"
        "Checked when a remesh runs (ValueError naming the option).");
    rar.def(init_from_kwargs<RemeshOptions>("RemeshOptions"), "RemeshOptions(**fields)")
        .def_property(
            "mode", [](const RemeshOptions& o) { return mode_name(o.mode); },
            [](RemeshOptions& o, const std::string& name) { o.mode = parse_mode(name); }, "'uniform' or 'adaptive'");
    std::vector<const char*> rar_fields{"mode"};
    using R = RemeshOptions;
    def_fields(rar, rar_fields, "target_edge_length", &R::target_edge_length, "target_vertices", &R::target_vertices,
               "tolerance", &R::tolerance, "min_edge_length", &R::min_edge_length, "max_edge_length",
               &R::max_edge_length, "max_error", &R::max_error, "iterations", &R::iterations, "feature_angle_deg",
               &R::feature_angle_deg, "project", &R::project);
    def_repr(rar, "RemeshOptions", rar_fields);
    rar.def(
        "validate", [](const RemeshOptions& o) { validate(o); },
        "Raises ValueError naming the first field that breaks its rule (what a remesh checks first).");

    py::class_<SmallAngleOptions> angles(
        m, "SmallAngleOptions",
        "Options of the small-angle removal (phase 2). max_error 0 means the default (0.2% of\n"
        "the reference's bounding-box diagonal), inf no bound. Checked when the removal runs.");
    angles.def(init_from_kwargs<SmallAngleOptions>("SmallAngleOptions"), "SmallAngleOptions(**fields)");
    std::vector<const char*> angle_fields;
    using S = SmallAngleOptions;
    def_fields(angles, angle_fields, "min_angle_deg", &S::min_angle_deg, "max_angle_deg", &S::max_angle_deg,
               "max_error", &S::max_error, "max_passes", &S::max_passes, "quality_sweeps", &S::quality_sweeps);
    def_repr(angles, "SmallAngleOptions", angle_fields);
    angles.def(
        "validate", [](const SmallAngleOptions& o) { validate(o); },
        "Raises ValueError naming the first field that breaks its rule (what a removal checks first).");
}

}  // namespace lwr::python
