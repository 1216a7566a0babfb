// The Python module `_native`: the only code that knows Python. One bind_* function per stage.
#include "mesh/progress.h"
#include "python/bindings.h"

PYBIND11_MODULE(_native, m) {
    m.doc() = "Live-wire Remesh native core: mesh checks, quality measures, tracing, segmentation, remeshing";
    pybind11::register_exception<lwr::Cancelled>(m, "Cancelled");
    lwr::python::bind_mesh(m);
    lwr::python::bind_measures(m);
    lwr::python::bind_io(m);
    lwr::python::bind_livewire(m);
    lwr::python::bind_segmentation(m);
    lwr::python::bind_small_angles(m);
    lwr::python::bind_remeshing(m);
}
