// Progress reporting and cancellation shared by every long-running stage.
#pragma once

#include <functional>
#include <stdexcept>

namespace lwr {

//! Called with a fraction in [0, 1]; returning false asks the computation to stop.
using Progress = std::function<bool(double)>;

//! Thrown when a Progress callback returned false. The stage's inputs are left untouched.
struct Cancelled : std::runtime_error {
    Cancelled() : std::runtime_error("cancelled by the user") {}
};

//! Reports `fraction` and throws Cancelled if the callback asks to stop.
inline void report_progress(const Progress& progress, double fraction) {
    if (progress && !progress(fraction)) throw Cancelled();
}

}  // namespace lwr
