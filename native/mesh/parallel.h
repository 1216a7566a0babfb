// The one way the core splits independent per-element work over both cores.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

namespace lwr {

//! Below this many items a second thread costs more than it saves (start-up about 30 us).
constexpr int kMinParallelItems = 1024;

//! Runs fn(i) for i in [0, n) on up to two threads; fn must only read what other calls write
//! (const queries, or writes to element i). Both threads take chunks from a shared counter, so
//! on a busy machine a helper scheduled late takes less work; it is detached, and one that starts
//! after all chunks are taken touches only the shared counters. An exception from fn (on either
//! thread) stops the remaining chunks and is rethrown here once no chunk is running, so the
//! process never terminates and fn's captures are never used after this returns.
template <class Fn>
void parallel_for(int n, const Fn& fn) {
    const int threads = std::min(2, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    if (threads < 2 || n < kMinParallelItems) {
        for (int i = 0; i < n; ++i) fn(i);
        return;
    }
    struct Chunks {
        std::atomic<int> next{0}, done{0};
        std::atomic<bool> failed{false};
        std::mutex mutex;
        std::exception_ptr error;
    };
    const auto chunks = std::make_shared<Chunks>();
    const int size = std::max(64, n / 32);
    auto work = [chunks, size, n, &fn] {
        for (;;) {
            const int begin = chunks->next.fetch_add(size);
            if (begin >= n) return;
            const int end = std::min(n, begin + size);
            if (!chunks->failed.load(std::memory_order_relaxed)) {
                try {
                    for (int i = begin; i < end; ++i) fn(i);
                } catch (...) {
                    const std::lock_guard<std::mutex> lock(chunks->mutex);
                    if (!chunks->error) chunks->error = std::current_exception();
                    chunks->failed = true;
                }
            }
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
    if (chunks->error) std::rethrow_exception(chunks->error);
}

}  // namespace lwr
