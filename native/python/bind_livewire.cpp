#include "livewire/livewire.h"
#include "python/arrays.h"
#include "python/bindings.h"

#include <memory>
#include <optional>
#include <string>

namespace lwr::python {

namespace {

LiveWireOptions::Metric parse_metric(const std::string& name) {
    return parse_choice<LiveWireOptions::Metric>(
        name,
        {{"anisotropic", LiveWireOptions::Metric::Anisotropic}, {"isotropic", LiveWireOptions::Metric::Isotropic}},
        "LiveWire: metric");
}

py::array_t<int> vertex_array(const Curve& c) {
    py::array_t<int> out(static_cast<py::ssize_t>(c.points.size()));
    auto o = out.mutable_unchecked<1>();
    for (size_t i = 0; i < c.points.size(); ++i) o(i) = c.points[i].vertex;
    return out;
}

py::array_t<int> edge_array(const Curve& c) {
    py::array_t<int> out({static_cast<py::ssize_t>(c.points.size()), py::ssize_t(2)});
    auto o = out.mutable_unchecked<2>();
    for (size_t i = 0; i < c.points.size(); ++i) {
        o(i, 0) = c.points[i].edge_v0;
        o(i, 1) = c.points[i].edge_v1;
    }
    return out;
}

}  // namespace

void bind_livewire(py::module_& m) {
    py::class_<Curve>(m, "Curve", "A traced curve: points on vertices or inside edges of the mesh it was traced on.")
        .def_property_readonly(
            "points",
            [](const Curve& c) {
                Points P(static_cast<Eigen::Index>(c.points.size()), 3);
                for (size_t i = 0; i < c.points.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = c.points[i].position;
                return P;
            },
            "(K, 3) float64 positions, in order (a closed curve does not repeat its first point).")
        .def_readonly("closed", &Curve::closed)
        .def_property_readonly(
            "control_points",
            [](const Curve& c) {
                return py::array_t<int>(static_cast<py::ssize_t>(c.control_points.size()), c.control_points.data());
            },
            "Index into `points` of each control vertex, in order.")
        .def_property_readonly("vertex", &vertex_array, "(K,) mesh vertex of each point, -1 inside an edge.")
        .def_property_readonly("edges", &edge_array, "(K, 2) edge (v0 < v1) holding each point, -1 -1 at a vertex.")
        .def_property_readonly(
            "t",
            [](const Curve& c) {
                py::array_t<double> out(static_cast<py::ssize_t>(c.points.size()));
                auto o = out.mutable_unchecked<1>();
                for (size_t i = 0; i < c.points.size(); ++i) o(i) = c.points[i].t;
                return out;
            },
            "(K,) position along the edge: point = (1 - t) V[v0] + t V[v1]; 0 at a vertex.")
        .def_property_readonly("length", &curve_length,
                               "Euclidean length of the polyline (closed: with the closing segment).")
        .def("__len__", [](const Curve& c) { return c.points.size(); })
        .def("__repr__", [](const Curve& c) {
            return "<Curve " + std::to_string(c.points.size()) + " points, " + std::to_string(c.control_points.size()) +
                   " control points" + (c.closed ? ", closed>" : ">");
        });

    py::class_<LiveWire>(m, "LiveWire",
                         "Live-wire tracing on one mesh: anisotropic geodesic curves through control vertices.")
        .def(py::init([](const py::handle& V_, const py::handle& F_, const std::string& metric, int steiner_points) {
                 const auto [V, F] = to_mesh_arrays(V_, F_);
                 LiveWireOptions options;
                 options.metric = parse_metric(metric);
                 options.steiner_points = steiner_points;
                 py::gil_scoped_release release;
                 return std::make_unique<LiveWire>(V, F, options);
             }),
             py::arg("V"), py::arg("F"), py::kw_only(), py::arg("metric") = "anisotropic",
             py::arg("steiner_points") = 3,
             "Builds curvature, metric and Steiner graph. ValueError for a bad mesh or option.")
        .def(
            "trace",
            [](const LiveWire& lw, const py::handle& controls_, bool closed) {
                const std::vector<int> controls = to_indices(controls_, lw.mesh().vertices_size(), "control_vertices");
                py::gil_scoped_release release;
                return lw.trace(controls, closed);
            },
            py::arg("control_vertices"), py::arg("closed") = false,
            "The curve through the control vertices in order (closed: back to the first). ValueError "
            "naming the problem for fewer than two, repeated consecutive, out-of-range or unconnected ones.")
        .def(
            "seed",
            [](LiveWire& lw, int v) {
                py::gil_scoped_release release;
                lw.seed(v);
            },
            py::arg("v"),
            "Propagates distances once from vertex v, for path_to(); v is seed_vertex from the start "
            "of the call, and path_to() from other threads reads the propagation as it goes.")
        .def(
            "path_to",
            [](const LiveWire& lw, int w, bool wait) -> py::object {
                if (!wait) {
                    std::optional<Curve> curve = lw.path_to_if_final(w);
                    return curve ? py::cast(*std::move(curve)) : py::none();
                }
                Curve curve;
                {
                    py::gil_scoped_release release;
                    curve = lw.path_to(w);
                }
                return py::cast(std::move(curve));
            },
            py::arg("w"), py::arg("wait") = true,
            "The curve from the seed to vertex w, from the stored propagation (instant once seed() "
            "returned). While a seed() runs in another thread, the vertices nearest the seed are "
            "ready first: wait=True waits for w's path, wait=False returns None until it is final.")
        .def_property_readonly("seed_vertex", &LiveWire::seed_vertex, "The seed vertex, -1 before seed().");
}

}  // namespace lwr::python
