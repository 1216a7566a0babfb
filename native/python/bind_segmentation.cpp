#include "livewire/livewire.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "python/progress.h"
#include "segmentation/segmentation.h"

#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <string>

namespace lwr::python {

namespace {

SegmentOptions::Method parse_method(const std::string& name) {
    return parse_choice<SegmentOptions::Method>(
        name, {{"refine", SegmentOptions::Method::Refine}, {"cut", SegmentOptions::Method::Cut}}, "segment: method");
}

using IntArray = py::array_t<long long, py::array::c_style | py::array::forcecast>;
using RealArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

int checked_int(long long x, const std::string& what) {
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
        throw py::value_error(what + ": index " + std::to_string(x) + " out of range");
    return static_cast<int>(x);
}

//! True/False (Python or numpy); anything else is a ValueError naming the curve.
bool closed_flag(const py::handle& x, const std::string& what) {
    if (py::isinstance<py::bool_>(x) || py::isinstance(x, py::module_::import("numpy").attr("bool_")))
        return x.cast<bool>();
    throw py::value_error(what + ": closed must be True or False, got " + std::string(py::repr(x)));
}

//! A curve given as a dict of arrays: vertex (K,), edges (K, 2), t (K,), closed, and optionally
//! control_points (indices into the K points: the vertices refine keeps where they are).
Curve curve_from_dict(const py::dict& d, const std::string& what) {
    for (const char* key : {"vertex", "edges", "t"})
        if (!d.contains(key)) throw py::value_error(what + ": missing key '" + key + "'");
    const IntArray vertex = IntArray::ensure(d["vertex"]);
    const IntArray edges = IntArray::ensure(d["edges"]);
    const RealArray t = RealArray::ensure(d["t"]);
    if (!vertex || vertex.ndim() != 1) throw py::value_error(what + "['vertex'] must be a 1-D integer array");
    const py::ssize_t k = vertex.shape(0);
    if (!edges || edges.ndim() != 2 || edges.shape(0) != k || edges.shape(1) != 2)
        throw py::value_error(what + "['edges'] must be a (K, 2) integer array, K = len(vertex)");
    if (!t || t.ndim() != 1 || t.shape(0) != k) throw py::value_error(what + "['t'] must be a (K,) array");
    Curve c;
    c.closed = d.contains("closed") && closed_flag(d["closed"], what);
    if (d.contains("control_points")) {
        const IntArray controls = IntArray::ensure(d["control_points"]);
        if (!controls || controls.ndim() != 1)
            throw py::value_error(what + "['control_points'] must be a 1-D integer array");
        for (py::ssize_t i = 0; i < controls.shape(0); ++i) {
            const long long j = controls.at(i);
            if (j < 0 || j >= k)
                throw py::value_error(what + "['control_points'][" + std::to_string(i) + "]: point " +
                                      std::to_string(j) + " out of range (" + std::to_string(k) + " points)");
            c.control_points.push_back(static_cast<int>(j));
        }
    }
    auto v = vertex.unchecked<1>();
    auto e = edges.unchecked<2>();
    auto tt = t.unchecked<1>();
    for (py::ssize_t i = 0; i < k; ++i) {
        CurvePoint p;
        const std::string at = what + " point " + std::to_string(i);
        p.vertex = checked_int(v(i), at);
        if (p.vertex < 0) {
            p.vertex = -1;
            p.edge_v0 = checked_int(e(i, 0), at);
            p.edge_v1 = checked_int(e(i, 1), at);
            p.t = tt(i);
        }
        c.points.push_back(p);  // positions are recomputed from the indices by segment()
    }
    return c;
}

}  // namespace

void bind_segmentation(py::module_& m) {
    m.attr("REFINE_ERROR_SHARE") = kRefineErrorShare;
    m.def(
        "segment",
        [](const py::handle& V_, const py::handle& F_, const py::list& curves_, const std::string& method, bool smooth,
           const py::object& max_error, bool return_report, bool return_sources,
           const py::object& progress) -> py::object {
            const auto [V, F] = to_mesh_arrays(V_, F_);
            SegmentOptions options;
            options.method = parse_method(method);
            options.progress = wrap_progress(progress);
            options.smooth = smooth;
            if (!max_error.is_none()) options.max_error = max_error.cast<double>();  // checked by segment()

            // Curve objects and dicts now; (control_vertices, closed) pairs are traced below.
            std::vector<Curve> curves(curves_.size());
            std::vector<std::pair<size_t, std::vector<int>>> to_trace;
            std::vector<uint8_t> closed(curves_.size(), 0);
            for (size_t i = 0; i < curves_.size(); ++i) {
                const py::handle item = curves_[i];
                const std::string what = "curves[" + std::to_string(i) + "]";
                if (py::isinstance<Curve>(item)) {
                    curves[i] = py::cast<Curve>(item);
                } else if (py::isinstance<py::dict>(item)) {
                    curves[i] = curve_from_dict(py::reinterpret_borrow<py::dict>(item), what);
                } else if (py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) {
                    const py::sequence pair = py::reinterpret_borrow<py::sequence>(item);
                    if (pair.size() != 2) throw py::value_error(what + ": expected (control_vertices, closed)");
                    to_trace.push_back(
                        {i, to_indices(pair[0], static_cast<int>(V.rows()), (what + " control_vertices").c_str())});
                    closed[i] = closed_flag(pair[1], what);
                } else {
                    throw py::value_error(what + ": expected a Curve, a dict of arrays or (control_vertices, closed)");
                }
            }

            SegmentResult r;
            double seconds = 0;
            {
                py::gil_scoped_release release;
                if (!to_trace.empty()) {
                    const LiveWire lw(V, F);
                    for (const auto& [i, controls] : to_trace) curves[i] = lw.trace(controls, closed[i]);
                }
                const auto t0 = std::chrono::steady_clock::now();
                r = segment(V, F, curves, options);
                seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            }
            py::tuple out = py::make_tuple(r.mesh.points(), r.mesh.faces(), Labels(r.mesh.labels()));
            if (return_sources) {
                auto as_array = [](const std::vector<int>& x) {
                    return Eigen::VectorXi(
                        Eigen::Map<const Eigen::VectorXi>(x.data(), static_cast<Eigen::Index>(x.size())));
                };
                out = py::make_tuple(out[0], out[1], out[2], as_array(r.face_source), as_array(r.vertex_source));
            }
            if (!return_report) return out;
            py::dict report;
            put(report, "segments", r.segments, "added_vertices", r.added_vertices, "moved_vertices", r.moved_vertices);
            put(report, "gaps", r.gaps, "small_angle_faces", r.small_angle_faces, "seconds", seconds);
            py::list items(out);
            items.append(report);
            return py::tuple(items);
        },
        py::arg("V"), py::arg("F"), py::arg("curves"), py::kw_only(), py::arg("method") = "refine",
        py::arg("smooth") = true, py::arg("max_error") = py::none(), py::arg("return_report") = false,
        py::arg("return_sources") = false, py::arg("progress") = py::none(),
        "Cuts the mesh along the curves and labels the faces by region: returns (V, F, labels) with "
        "int32 labels 0..k-1, plus a report dict {segments, added_vertices, moved_vertices, gaps, "
        "small_angle_faces, seconds} when return_report. Each curve is a core.Curve, a dict with "
        "arrays vertex (K,), edges (K, 2), t (K,), closed and optionally control_points, or a (control_vertices, "
        "closed) pair "
        "traced with a default LiveWire. method 'refine' (the paper's, few new vertices) or 'cut' "
        "(every curve point becomes a vertex). refine keeps the control vertices where they are and "
        "every triangle it makes within REFINE_ERROR_SHARE of max_error of the input surface (default: 0.2% of "
        "the bbox diagonal; inf: no such limit). No curves: one segment. ValueError for bad curves. "
        "return_sources: (V, F, labels, face_source, vertex_source), int32 arrays: per face the input "
        "triangle it is, unchanged, or -1 where the curves changed the mesh; per vertex the input "
        "vertex it is, or -1 for a new one (before the report). progress(fraction) returning False "
        "raises Cancelled.");
}

}  // namespace lwr::python
