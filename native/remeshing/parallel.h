// The remeshing stage's one way of using both cores for independent per-element work.
#pragma once

#include <algorithm>
#include <thread>

namespace lwr {

//! Runs fn(i) for i in [0, n) on up to two threads (the queries it makes must be const).
template <class Fn>
void parallel_for(int n, const Fn& fn) {
    const int threads = std::min(2, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    if (threads < 2 || n < 4096) {
        for (int i = 0; i < n; ++i) fn(i);
        return;
    }
    const int half = n / 2;
    std::thread worker([&] {
        for (int i = half; i < n; ++i) fn(i);
    });
    for (int i = 0; i < half; ++i) fn(i);
    worker.join();
}

}  // namespace lwr
