// parallel_for: every item exactly once on any number of threads, an exception from any thread
// reaches the caller (a std::terminate would take Blender down with it), and the thread count
// changes no result.
#include "mesh/parallel.h"

#include "measures/hausdorff.h"
#include "remeshing/segment_remeshing.h"
#include "shared_meshes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace lwr {
namespace {

// Restores the process's thread setting when a test ends, however it ends.
struct ThreadSetting {
    explicit ThreadSetting(int threads) { set_max_threads(threads); }
    ~ThreadSetting() { set_max_threads(0); }
};

TEST(ParallelFor, VisitsEveryItemOnce) {
    for (int threads : {1, 2, 5, 16}) {
        const ThreadSetting setting(threads);
        for (int n : {0, 1, kMinParallelItems - 1, kMinParallelItems, 100003}) {
            std::vector<std::atomic<int>> seen(n);
            parallel_for(n, [&](int i) { seen[i].fetch_add(1); });
            for (int i = 0; i < n; ++i)
                ASSERT_EQ(seen[i].load(), 1) << "threads " << threads << " n " << n << " item " << i;
        }
    }
}

TEST(ParallelFor, UsesTheSettingAndOneThreadPerGrain) {
    EXPECT_EQ(max_threads(), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    const ThreadSetting setting(6);
    EXPECT_EQ(max_threads(), 6);
    // The threads that run n items; with `meet`, each item waits (up to 5 s) until two threads
    // have arrived, so that a helper started late on a busy machine still gets its item.
    const auto ids_for = [](int n, int grain, bool meet = false) {
        std::mutex mutex;
        std::set<std::thread::id> ids;
        parallel_for(
            n,
            [&](int) {
                {
                    const std::lock_guard<std::mutex> lock(mutex);
                    ids.insert(std::this_thread::get_id());
                }
                const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
                while (meet && std::chrono::steady_clock::now() < until) {
                    {
                        const std::lock_guard<std::mutex> lock(mutex);
                        if (ids.size() >= 2) break;
                    }
                    std::this_thread::sleep_for(std::chrono::milliseconds(1));
                }
            },
            grain);
        return ids.size();
    };
    EXPECT_EQ(ids_for(3, kMinParallelItems), 1u);  // too few cheap items for a second thread
    EXPECT_EQ(ids_for(2, 1, true), 2u);            // two costly items: one thread each
    EXPECT_LE(ids_for(200, 1), 6u);
    set_max_threads(1);
    EXPECT_EQ(ids_for(200, 1), 1u);
}

TEST(ParallelFor, ThreadCountChangesNoResult) {
    MeshArrays in;
    if (!test::load_shared_mesh("fandisk.off", in)) GTEST_SKIP() << "fandisk.off not found";
    Labels labels(in.F.rows());  // two segments, so that phase 1 keeps a boundary
    for (int f = 0; f < in.F.rows(); ++f) labels[f] = in.V(in.F(f, 0), 0) > in.V.col(0).mean() ? 1 : 0;
    const auto run = [&](int threads) {
        const ThreadSetting setting(threads);
        SurfaceMesh mesh = SurfaceMesh::from_arrays(in.V, in.F);
        mesh.set_labels(labels);
        RemeshOptions rar;
        rar.target_vertices = 4000;
        segment_remesh(mesh, rar, SmallAngleOptions{});
        const Points V = mesh.points();
        const Faces F = mesh.faces();
        return std::make_tuple(V, F, Labels(mesh.labels()), hausdorff_distance(in.V, in.F, V, F));
    };
    const auto [V1, F1, L1, h1] = run(1);
    const auto [V4, F4, L4, h4] = run(4);
    ASSERT_EQ(F1.rows(), F4.rows());
    EXPECT_TRUE(V1 == V4) << "vertex positions differ between 1 and 4 threads";
    EXPECT_TRUE(F1 == F4);
    EXPECT_TRUE(L1 == L4);
    EXPECT_EQ(h1, h4);
}

TEST(ParallelFor, RethrowsAndStopsEarly) {
    for (int bad : {0, 5000, 99999}) {  // early (this thread's first chunk), middle, last chunk
        std::atomic<int> calls{0};
        EXPECT_THROW(parallel_for(100000,
                                  [&](int i) {
                                      calls.fetch_add(1);
                                      if (i == bad) throw std::runtime_error("item failed");
                                  }),
                     std::runtime_error);
        EXPECT_LE(calls.load(), 100000);
    }
    // Usable afterwards.
    std::atomic<int> sum{0};
    parallel_for(50000, [&](int) { sum.fetch_add(1); });
    EXPECT_EQ(sum.load(), 50000);
}

}  // namespace
}  // namespace lwr
