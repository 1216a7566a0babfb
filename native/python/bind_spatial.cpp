#include "python/arrays.h"
#include "python/bindings.h"
#include "spatial/aabb_tree.h"

#include <limits>
#include <memory>

namespace lwr::python {

void bind_spatial(py::module_& m) {
    // The AABB tree as Python sees it: the ray query the live-wire tool picks with.
    py::class_<AabbTree>(m, "RayCaster",
                         "First-hit ray queries on a triangle mesh (an AABB tree over its faces, "
                         "built once). The tree keeps its own copy of the triangles.")
        .def(py::init([](const py::handle& V_, const py::handle& F_) {
                 const auto [V, F] = to_mesh_arrays(V_, F_);
                 if (F.rows() == 0) throw py::value_error("RayCaster: F has no faces");
                 py::gil_scoped_release release;
                 return std::make_unique<AabbTree>(V, F);
             }),
             py::arg("V"), py::arg("F"),
             "Builds the tree over the triangles F of V (the GIL is released meanwhile). "
             "ValueError for an empty F, a bad shape or dtype, an index out of range or a "
             "non-finite coordinate.")
        .def(
            "cast",
            [](const AabbTree& tree, const py::handle& origin_, const py::handle& direction_,
               double t_max) -> py::object {
                const Vec3 origin = to_vec3(origin_, "origin");
                const Vec3 direction = to_vec3(direction_, "direction");
                RayHit hit;
                {
                    py::gil_scoped_release release;
                    hit = tree.ray_cast(origin, direction, t_max);  // a zero direction: ValueError
                }
                if (hit.face < 0) return py::none();
                return py::make_tuple(hit.face, hit.t);
            },
            py::arg("origin"), py::arg("direction"), py::arg("t_max") = std::numeric_limits<double>::infinity(),
            "(face, t) of the first triangle met by origin + t * direction, 0 <= t <= t_max, from "
            "either side (face: a row of F; t in units of direction, which need not be of unit "
            "length), or None when the ray meets none. ValueError for an origin or direction "
            "that is not 3 finite numbers, a zero direction or a negative t_max.")
        .def_property_readonly("face_count", &AabbTree::face_count, "Number of triangles.");
}

}  // namespace lwr::python
