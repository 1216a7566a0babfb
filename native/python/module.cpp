// The Python module `_native`: the only code that knows Python. One bind_* function per stage.
#include "python/bindings.h"

PYBIND11_MODULE(_native, m) {
    m.doc() = "Live-wire Remesh native core: mesh checks, quality measures, tracing, segmentation, remeshing";
    lwr::python::bind_mesh(m);
    lwr::python::bind_measures(m);
}
