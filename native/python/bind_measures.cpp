#include "measures/quality.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace lwr::python {

void bind_measures(py::module_& m) {
    m.def(
        "quality",
        [](const py::handle& V_, const py::handle& F_) {
            const Points V = to_points(V_);
            const Faces F = to_faces(F_, static_cast<int>(V.rows()));
            QualityReport r;
            {
                py::gil_scoped_release release;
                r = quality(V, F);
            }
            py::dict d;
            d["vertices"] = r.vertices;
            d["faces"] = r.faces;
            d["q_min"] = r.q_min;
            d["q_avg"] = r.q_avg;
            d["angle_min"] = r.angle_min;
            d["angle_min_avg"] = r.angle_min_avg;
            d["angle_max"] = r.angle_max;
            d["small_angle_percent"] = r.small_angle_percent;
            d["ar_max"] = r.ar_max;
            d["ar_avg"] = r.ar_avg;
            d["regular_percent"] = r.regular_percent;
            return d;
        },
        py::arg("V"), py::arg("F"),
        "The paper's measures (Sec. 4.1) as a dict; angles in degrees, shares in percent.");
    m.def(
        "face_min_angles",
        [](const py::handle& V_, const py::handle& F_) {
            const Points V = to_points(V_);
            const Faces F = to_faces(F_, static_cast<int>(V.rows()));
            py::gil_scoped_release release;
            return face_min_angles(V, F);
        },
        py::arg("V"), py::arg("F"), "Smallest angle of every triangle, in degrees.");
}

}  // namespace lwr::python
