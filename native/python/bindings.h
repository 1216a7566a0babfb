#pragma once

#include <pybind11/pybind11.h>

namespace lwr {
struct SmallAngleReport;
}

namespace lwr::python {

//! The phase-2 report as a Python dict (bad_before, bad_after, min angles, operation counts).
pybind11::dict to_dict(const SmallAngleReport& report);
//! max_angle checked for phase 2: in (60, 180] degrees, else ValueError.
double checked_max_angle(double max_angle);
//! quality_sweeps checked for phase 2: in [0, 100], else ValueError.
int checked_quality_sweeps(int sweeps);

void bind_mesh(pybind11::module_& m);
void bind_measures(pybind11::module_& m);
void bind_io(pybind11::module_& m);
void bind_livewire(pybind11::module_& m);
void bind_spatial(pybind11::module_& m);
void bind_segmentation(pybind11::module_& m);
void bind_small_angles(pybind11::module_& m);
void bind_remeshing(pybind11::module_& m);

}  // namespace lwr::python
