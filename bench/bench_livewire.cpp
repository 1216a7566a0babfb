// Live-wire speed per stage (issue #4): ./build/bench/bench_livewire [lion-head.off path]
// On icosphere(6) (81,920 faces), the bumpy torus of bench/live_wire_tool.py (99,846 faces) and
// lion-head subdivided once and twice (66,696 and 266,784 faces): the stages of the LiveWire
// build, one seed (both metric variants, in parallel), the time until a seed's first path near
// the seed is final, path_to and a trace. Wall and CPU (all threads of the process) per stage,
// the load average of the machine and the peak RSS.
#include "curvature/curvature.h"
#include "io/mesh_io.h"
#include "livewire/livewire.h"
#include "livewire/metric.h"
#include "mesh/primitives.h"
#include "mesh/validate.h"

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

using namespace lwr;

namespace {

struct Stopwatch {
    std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
    std::clock_t cpu = std::clock();
    // {wall ms, CPU ms} since construction or the last lap.
    std::pair<double, double> lap() {
        const auto w = std::chrono::steady_clock::now();
        const std::clock_t c = std::clock();
        const std::pair<double, double> r{std::chrono::duration<double, std::milli>(w - wall).count(),
                                          1e3 * double(c - cpu) / CLOCKS_PER_SEC};
        wall = w;
        cpu = c;
        return r;
    }
};

// bench/live_wire_tool.py's mesh: a torus (R = 1, r = 0.35) with bumps, n x m quads split in two.
MeshArrays bumpy_torus(int faces) {
    const int n = std::max(static_cast<int>(std::lround(std::sqrt(faces / 2.0 * 3.0))), 8);
    const int m = std::max(static_cast<int>(std::lround(faces / 2.0 / n)), 8);
    const double pi = 3.14159265358979323846;
    MeshArrays out;
    out.V.resize(n * m, 3);
    out.F.resize(2 * n * m, 3);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) {
            const double u = 2 * pi * i / n, v = 2 * pi * j / m;
            const double r = 0.35 * (1 + 0.15 * std::sin(7 * u) * std::sin(3 * v));
            out.V.row(i * m + j) << (1 + r * std::cos(v)) * std::cos(u), (1 + r * std::cos(v)) * std::sin(u),
                r * std::sin(v);
            const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m,
                      d = i * m + (j + 1) % m;
            out.F.row(i * m + j) << a, b, c;
            out.F.row(n * m + i * m + j) << a, c, d;
        }
    return out;
}

// A vertex `rings` edge rings from v (breadth first; the last one reached).
int ring_vertex(const SurfaceMesh& mesh, int v, int rings) {
    std::vector<int> front = {v}, seen = {v};
    for (int r = 0; r < rings; ++r) {
        std::vector<int> next;
        for (int u : front)
            mesh.for_each_outgoing(u, [&](int h) {
                const int w = mesh.to_vertex(h);
                if (std::find(seen.begin(), seen.end(), w) == seen.end()) {
                    seen.push_back(w);
                    next.push_back(w);
                }
            });
        if (next.empty()) break;
        front.swap(next);
    }
    return front.back();
}

void row(const char* stage, std::pair<double, double> t) {
    std::printf("| %s | %.1f | %.1f |\n", stage, t.first, t.second);
}

double peak_mb() {
    rusage r;
    getrusage(RUSAGE_SELF, &r);
    return r.ru_maxrss / 1024.0;
}

void report(const std::string& name, const MeshArrays& m) {
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    std::printf("\n%s: %ld faces, load average %.2f\n\n| stage | wall ms | CPU ms |\n|---|---:|---:|\n", name.c_str(),
                static_cast<long>(m.F.rows()), load[0]);
    Stopwatch sw;
    const SurfaceMesh mesh = validated_mesh(m.V, m.F, "bench");
    row("SurfaceMesh (validated)", sw.lap());
    const Curvature c = principal_curvatures(mesh);
    row("principal_curvatures", sw.lap());
    const MetricField a = anisotropic_metric(c, PrincipalDirection::Max),
                      b = anisotropic_metric(c, PrincipalDirection::Min);
    row("two metric fields", sw.lap());
    LiveWire lw(m.V, m.F);
    row("LiveWire build (all of the above + graph)", sw.lap());
    // Median of 5 seeds spread over the mesh.
    std::vector<std::pair<double, double>> seeds;
    for (int i = 0; i < 5; ++i) {
        lw.seed((i * 104729) % mesh.vertices_size());
        seeds.push_back(sw.lap());
    }
    std::sort(seeds.begin(), seeds.end());
    row("seed, both variants (median of 5)", seeds[2]);
    // The first path the tool can draw after a click: from another thread, the time from the
    // start of seed() until path_to_if_final() of a vertex 10 edge rings away answers; then the
    // seed's own time with that reader beside it.
    std::vector<double> first;
    for (int i = 0; i < 5; ++i) {
        const int seed = (i * 104729 + 17) % mesh.vertices_size();
        const int near = ring_vertex(mesh, seed, 10);
        const auto t0 = std::chrono::steady_clock::now();
        std::atomic<double> answered{-1};
        std::thread reader([&] {
            // Asked every 0.5 ms, as a UI asks on its events (not spinning, which would slow
            // the seed: it lets a waiting reader in between two steps).
            while (lw.seed_vertex() != seed || !lw.path_to_if_final(near))
                std::this_thread::sleep_for(std::chrono::microseconds(500));
            answered = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        });
        lw.seed(seed);
        reader.join();
        first.push_back(answered);
    }
    sw.lap();
    std::sort(first.begin(), first.end());
    std::printf("| seed, first path final (10 rings out, median of 5) | %.1f | |\n", first[2]);
    const int n = 1000;
    size_t points = 0;
    for (int i = 0; i < n; ++i) points += lw.path_to((i * 7919) % mesh.vertices_size()).points.size();
    const auto q = sw.lap();
    std::printf("| path_to (mean of %d, %zu points) | %.4f | %.4f |\n", n, points / n, q.first / n, q.second / n);
    lw.trace({0, mesh.vertices_size() / 2});
    row("trace, one piece", sw.lap());
    LiveWireOptions iso;
    iso.metric = LiveWireOptions::Metric::Isotropic;
    LiveWire lw_iso(m.V, m.F, iso);
    sw.lap();
    lw_iso.seed(0);
    row("seed, isotropic (one propagation)", sw.lap());
    std::printf("\npeak RSS %.0f MB\n", peak_mb());
}

}  // namespace

int main(int argc, char** argv) {
    report("icosphere(6)", icosphere(6));
    report("bumpy torus (bench/live_wire_tool.py)", bumpy_torus(100000));
    const std::string lion = argc > 1 ? argv[1] : std::string(LWR_MESH_DIR) + "/lion-head.off";
    if (!std::ifstream(lion)) {
        std::printf("\n%s not readable: lion-head skipped\n", lion.c_str());
        return 0;
    }
    const MeshArrays lion_once = subdivide_midpoint(read_mesh(lion), 1);
    report("lion-head subdivided once", lion_once);
    report("lion-head subdivided twice", subdivide_midpoint(lion_once, 1));
}
