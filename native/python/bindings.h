#pragma once

#include <pybind11/pybind11.h>

namespace lwr::python {

void bind_mesh(pybind11::module_& m);
void bind_measures(pybind11::module_& m);
void bind_io(pybind11::module_& m);
void bind_livewire(pybind11::module_& m);
void bind_segmentation(pybind11::module_& m);
void bind_small_angles(pybind11::module_& m);
void bind_remeshing(pybind11::module_& m);

}  // namespace lwr::python
