// A Python progress callback as a core Progress: the GIL is taken only around the call.
#pragma once

#include "mesh/progress.h"

#include <pybind11/pybind11.h>

namespace lwr::python {

//! None -> empty Progress. The returned function may be called from a thread without the GIL.
//! A callback returning False (or raising) cancels; any other value continues.
inline Progress wrap_progress(const pybind11::object& callback) {
    if (callback.is_none()) return {};
    return [callback](double fraction) {
        pybind11::gil_scoped_acquire gil;
        pybind11::object result = callback(fraction);
        return !(result.is(pybind11::bool_(false)));
    };
}

}  // namespace lwr::python
