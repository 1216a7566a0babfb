// The Python module `_native`: the only code that knows Python. One bind_* function per stage.
#include "mesh/parallel.h"
#include "mesh/progress.h"
#include "python/bindings.h"

#include <string>

PYBIND11_MODULE(_native, m) {
    m.doc() = "Live-wire Remesh native core: mesh checks, quality measures, tracing, segmentation, remeshing";
    pybind11::register_exception<lwr::Cancelled>(m, "Cancelled");
    m.def(
        "set_threads",
        [](int threads) {
            if (threads < 0)
                throw pybind11::value_error("threads must be >= 0 (0: every core), got " + std::to_string(threads));
            lwr::set_max_threads(threads);
        },
        pybind11::arg("threads"),
        "How many threads the core uses, for the whole process; 0 (the default) uses every core.\n"
        "Only the speed changes: results are the same for every thread count.");
    m.def("threads", &lwr::max_threads, "The number of threads the core uses now.");
    lwr::python::bind_mesh(m);
    lwr::python::bind_measures(m);
    lwr::python::bind_io(m);
    lwr::python::bind_livewire(m);
    lwr::python::bind_spatial(m);
    lwr::python::bind_segmentation(m);
    lwr::python::bind_options(m);
    lwr::python::bind_small_angles(m);
    lwr::python::bind_remeshing(m);
}
