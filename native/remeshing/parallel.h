// The remeshing stage's one way of using both cores for independent per-element work.
#pragma once

#include <algorithm>
#include <atomic>
#include <memory>
#include <system_error>
#include <thread>

namespace lwr {

// Below this many items a second thread costs more than it saves (start-up about 30 us).
constexpr int kMinParallel = 1024;

//! Runs fn(i) for i in [0, n) on up to two threads (the queries it makes must be const).
template <class Fn>
void parallel_for(int n, const Fn& fn) {
    const int threads = std::min(2, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    if (threads < 2 || n < kMinParallel) {
        for (int i = 0; i < n; ++i) fn(i);
        return;
    }
    // Both threads take chunks from a shared counter, so on a busy machine a helper that is
    // scheduled late takes less work. The helper is detached: one that starts after all chunks
    // are taken is never waited for, and it then touches only the shared counters.
    struct Chunks {
        std::atomic<int> next{0}, done{0};
    };
    const auto chunks = std::make_shared<Chunks>();
    const int size = std::max(64, n / 32);
    auto work = [chunks, size, n, &fn] {
        for (;;) {
            const int begin = chunks->next.fetch_add(size);
            if (begin >= n) return;
            const int end = std::min(n, begin + size);
            for (int i = begin; i < end; ++i) fn(i);
            chunks->done.fetch_add(end - begin, std::memory_order_release);
        }
    };
    try {
        std::thread(work).detach();
    } catch (const std::system_error&) {
        // No thread to be had: this one does all chunks.
    }
    work();
    while (chunks->done.load(std::memory_order_acquire) < n) std::this_thread::yield();
}

}  // namespace lwr
