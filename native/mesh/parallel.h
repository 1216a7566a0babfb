// The one way the core splits independent work over the machine's cores.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

namespace lwr {

//! Below this many cheap items a further thread costs more than it saves (start-up about 30 us).
constexpr int kMinParallelItems = 1024;

namespace detail {
inline std::atomic<int> thread_setting{0};  // 0: every core
}

//! How many threads parallel_for uses, for the whole process (0: every core). Like a render's
//! thread setting, it changes only the speed: parallel_for's items are independent, so results
//! never depend on it.
inline void set_max_threads(int threads) { detail::thread_setting = std::max(0, threads); }

//! The threads parallel_for may use: the set_max_threads setting, else every core.
inline int max_threads() {
    const int set = detail::thread_setting.load(std::memory_order_relaxed);
    return set > 0 ? set : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

//! Runs fn(i) for i in [0, n) on up to max_threads() threads, one more per `grain` items (1 for
//! items as costly as a whole search); fn must only read what other calls write (const queries,
//! or writes to element i). The threads take chunks from a shared counter, so a thread scheduled
//! late takes less work; helpers are detached, and one that starts after all chunks are taken
//! touches only the shared counters. An exception from fn (on any thread) stops the remaining
//! chunks and is rethrown here once no chunk is running, so the process never terminates and
//! fn's captures are never used after this returns.
template <class Fn>
void parallel_for(int n, const Fn& fn, int grain = kMinParallelItems) {
    const int threads = std::min(max_threads(), n / std::max(1, grain));
    if (threads < 2) {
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
    const int size = std::max(1, n / (16 * threads));  // enough chunks to even out uneven items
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
    for (int t = 1; t < threads; ++t) {
        try {
            std::thread(work).detach();
        } catch (const std::system_error&) {
            break;  // no further thread to be had: the running ones share the chunks
        }
    }
    work();
    while (chunks->done.load(std::memory_order_acquire) < n) std::this_thread::yield();
    if (chunks->error) std::rethrow_exception(chunks->error);
}

}  // namespace lwr
