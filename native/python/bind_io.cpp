#include "io/mesh_io.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace lwr::python {

void bind_io(py::module_& m) {
    m.def(
        "read_mesh",
        [](const std::string& path) {
            MeshArrays mesh;
            {
                py::gil_scoped_release release;
                mesh = read_mesh(path);
            }
            return py::make_tuple(py::cast(std::move(mesh.V)), py::cast(std::move(mesh.F)));
        },
        py::arg("path"),
        "Read an OFF, OBJ, PLY or STL file as (V, F); n-gons are fan-triangulated. ValueError "
        "names the file and what is wrong.");
    m.def(
        "write_mesh",
        [](const std::string& path, const py::handle& V_, const py::handle& F_) {
            const auto [V, F] = to_mesh_arrays(V_, F_);
            try {
                py::gil_scoped_release release;
                write_mesh(path, V, F);
            } catch (const std::runtime_error& e) {  // the file system's refusal: OSError
                PyErr_SetString(PyExc_OSError, e.what());
                throw py::error_already_set();
            }
        },
        py::arg("path"), py::arg("V"), py::arg("F"),
        "Write (V, F) as .off, .obj, .ply or .stl; the file appears whole or not at all. ValueError for "
        "bad arrays or an unknown extension, OSError naming the path when the file system refuses.");
}

}  // namespace lwr::python
