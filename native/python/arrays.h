// Checked conversion of numpy arrays into the core's array types: wrong shapes, dtypes,
// non-finite coordinates and index overflow become ValueErrors before any geometry runs.
#pragma once

#include "mesh/types.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>

namespace lwr::python {

namespace py = pybind11;

//! (n, 3) real array -> Points. \throw py::value_error naming `what`
Points to_points(const py::handle& obj, const char* what = "V");
//! (m, 3) integer array -> Faces; indices must fit in [0, n_vertices). \throw py::value_error
Faces to_faces(const py::handle& obj, int n_vertices, const char* what = "F");
//! (m,) integer array -> Labels. \throw py::value_error
Labels to_labels(const py::handle& obj, int n_faces, const char* what = "labels");
//! to_points(V) and to_faces(F) against its vertex count, in one call.
MeshArrays to_mesh_arrays(const py::handle& V, const py::handle& F);
//! A `reference` argument: None, or a (V0, F0) tuple or list of a mesh with faces.
//! \throw py::value_error naming "reference", "reference V0" or "reference F0"
std::optional<MeshArrays> to_reference(const py::object& obj);

//! Three finite real numbers (a sequence or array of shape (3,)) -> Vec3. \throw py::value_error
Vec3 to_vec3(const py::handle& obj, const char* what);
//! 1-D integer array of vertex indices in [0, n_vertices).
std::vector<int> to_indices(const py::handle& obj, int n_vertices, const char* what);

}  // namespace lwr::python
