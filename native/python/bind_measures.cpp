#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "python/progress.h"

namespace lwr::python {

void bind_measures(py::module_& m) {
    m.def(
        "quality",
        [](const py::handle& V_, const py::handle& F_) {
            const auto [V, F] = to_mesh_arrays(V_, F_);
            QualityReport r;
            {
                py::gil_scoped_release release;
                r = quality(V, F);
            }
            py::dict d;
            put(d, "vertices", r.vertices, "faces", r.faces, "q_min", r.q_min, "q_avg", r.q_avg);
            put(d, "angle_min", r.angle_min, "angle_min_avg", r.angle_min_avg, "angle_max", r.angle_max,
                "small_angle_percent", r.small_angle_percent);
            put(d, "ar_max", r.ar_max, "ar_avg", r.ar_avg, "regular_percent", r.regular_percent);
            return d;
        },
        py::arg("V"), py::arg("F"), "The paper's measures (Sec. 4.1) as a dict; angles in degrees, shares in percent.");
    // One angle per triangle, without the GIL.
    const auto per_face = [](auto measure) {
        return [measure](const py::handle& V_, const py::handle& F_) {
            const auto [V, F] = to_mesh_arrays(V_, F_);
            py::gil_scoped_release release;
            return measure(V, F);
        };
    };
    m.def("face_min_angles", per_face(&face_min_angles), py::arg("V"), py::arg("F"),
          "Smallest angle of every triangle, in degrees.");
    m.def("face_max_angles", per_face(&face_max_angles), py::arg("V"), py::arg("F"),
          "Largest angle of every triangle, in degrees.");
    m.def(
        "hausdorff_percent",
        [](const py::handle& V1_, const py::handle& F1_, const py::handle& V2_, const py::handle& F2_, double spacing,
           const py::object& progress) {
            const Points V1 = to_points(V1_, "V1"), V2 = to_points(V2_, "V2");
            const Faces F1 = to_faces(F1_, static_cast<int>(V1.rows()), "F1");
            const Faces F2 = to_faces(F2_, static_cast<int>(V2.rows()), "F2");
            const Progress report = wrap_progress(progress);
            py::gil_scoped_release release;
            return hausdorff_percent(V1, F1, V2, F2, report, spacing);
        },
        py::arg("V1"), py::arg("F1"), py::arg("V2"), py::arg("F2"), py::kw_only(), py::arg("spacing") = 0.0,
        py::arg("progress") = py::none(),
        "Two-sided sampled Hausdorff distance, in percent of the first mesh's bounding-box diagonal: each mesh "
        "sampled at its vertices, edge midpoints and about 10 points per face; with spacing > 0 (a fraction "
        "of the larger diagonal) also a point per cell of that size in each face and points a quarter of it "
        "apart along each edge. progress(fraction) returning False raises Cancelled.");
    m.def(
        "bounding_box_diagonal", [](const py::handle& V_) { return bounding_box_diagonal(to_points(V_)); },
        py::arg("V"),
        "Length of the diagonal of the axis-aligned bounding box of the points V: "
        "what hausdorff_percent and the default error bound are relative to.");
}

}  // namespace lwr::python
