// Our uniform remesher against CGAL's Polygon_mesh_processing::isotropic_remeshing on the shared
// meshes: 10 iterations, borders kept as constraints on both sides. Prints a markdown table; usage:
//   bench_remesh_cgal [--runs N] [--threads T] [--pipeline] [mesh.off ...]
// Plain (the default): our RAR without error control, at the mean input edge length, against
// CGAL at the same length. --pipeline: the whole of ours with default options, the paper's
// pipeline at as many vertices as the input (segment along the section loop of
// tests/native/section_curve.h, then RAR with the boundary locked, small-angle removal and the
// quality pass), against CGAL at the edge length that gives as many vertices. --threads T: ours on T threads
// (default: every core); CGAL's remesher uses one. Each mesh is remeshed N times (default 5) by
// both, alternating, so that both see the same load; the table gives the median seconds of each
// and the median of the N per-run time ratios.
#include "io/mesh_io.h"
#include "livewire/livewire.h"
#include "measures/hausdorff.h"
#include "measures/quality.h"
#include "mesh/creases.h"
#include "mesh/parallel.h"
#include "remeshing/defaults.h"
#include "remeshing/remeshing.h"
#include "remeshing/segment_remeshing.h"
#include "section_curve.h"
#include "segmentation/segmentation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Run {
    lwr::Points V;
    lwr::Faces F;
    double seconds = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double mean_edge_length(const lwr::MeshArrays& m) {
    double sum = 0;
    for (int f = 0; f < m.F.rows(); ++f)
        for (int k = 0; k < 3; ++k) sum += (m.V.row(m.F(f, k)) - m.V.row(m.F(f, (k + 1) % 3))).norm();
    return sum / (3.0 * m.F.rows());  // interior edges counted twice, border edges once: close enough
}

Run run_ours(const lwr::MeshArrays& in, double length) {
    lwr::SurfaceMesh mesh = lwr::SurfaceMesh::from_arrays(in.V, in.F);
    lwr::RemeshOptions opt;
    opt.target_edge_length = length;
    opt.iterations = 10;
    // Plain RAR, like CGAL's: no error control (with it, at a fixed length, ours refines where
    // the chords stray and makes more vertices; see bench/README.md).
    opt.max_error = std::numeric_limits<double>::infinity();
    const auto t0 = std::chrono::steady_clock::now();
    lwr::remesh(mesh, opt);
    return {mesh.points(), mesh.faces(), seconds_since(t0)};
}

// The curve is the user's drawing, so it is traced before the clock starts.
std::vector<lwr::Curve> section_curve(const lwr::MeshArrays& in) {
    const lwr::LiveWire lw(in.V, in.F);
    return {lw.trace(lwr::test::section_controls(in.V, in.F), true)};
}

// The add-on's pipeline with its defaults (pipeline.py: core.segment, then
// core.segment_remesh with the input as reference).
Run run_pipeline(const lwr::MeshArrays& in, const std::vector<lwr::Curve>& curves) {
    const auto t0 = std::chrono::steady_clock::now();
    const lwr::SegmentResult seg = lwr::segment(in.V, in.F, curves, lwr::SegmentOptions{});
    lwr::SurfaceMesh mesh = lwr::SurfaceMesh::from_arrays(seg.mesh.points(), seg.mesh.faces());
    mesh.set_labels(seg.mesh.labels());
    lwr::RemeshOptions rar;
    rar.target_vertices = static_cast<int>(in.V.rows());
    rar.feature_angle_deg = lwr::kDefaultCreaseAngleDeg;
    lwr::segment_remesh(mesh, rar, lwr::SmallAngleOptions{}, &in);  // the bound against the input
    return {mesh.points(), mesh.faces(), seconds_since(t0)};
}

Run run_cgal(const lwr::MeshArrays& in, double length) {
    CgalMesh mesh;
    std::vector<CgalMesh::Vertex_index> vi;
    for (int i = 0; i < in.V.rows(); ++i)
        vi.push_back(mesh.add_vertex(Kernel::Point_3(in.V(i, 0), in.V(i, 1), in.V(i, 2))));
    for (int f = 0; f < in.F.rows(); ++f) mesh.add_face(vi[in.F(f, 0)], vi[in.F(f, 1)], vi[in.F(f, 2)]);
    auto constrained = mesh.add_property_map<CgalMesh::Edge_index, bool>("e:constrained", false).first;
    for (auto e : mesh.edges())
        if (mesh.is_border(e)) constrained[e] = true;
    const auto t0 = std::chrono::steady_clock::now();
    PMP::isotropic_remeshing(
        faces(mesh), length, mesh,
        CGAL::parameters::number_of_iterations(10).edge_is_constrained_map(constrained).protect_constraints(false));
    const double s = seconds_since(t0);
    mesh.collect_garbage();
    Run r;
    r.seconds = s;
    r.V.resize(mesh.number_of_vertices(), 3);
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        r.V.row(v.idx()) << p.x(), p.y(), p.z();
    }
    r.F.resize(mesh.number_of_faces(), 3);
    int row = 0;
    for (auto f : mesh.faces()) {
        int k = 0;
        for (auto v : vertices_around_face(mesh.halfedge(f), mesh)) r.F(row, k++) = static_cast<int>(v.idx());
        ++row;
    }
    return r;
}

double median(std::vector<double> x) {
    std::sort(x.begin(), x.end());
    const size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

void print_row(const std::string& name, const char* who, const Run& r, const lwr::MeshArrays& in) {
    const lwr::QualityReport q = lwr::quality(r.V, r.F);
    const double hd = lwr::hausdorff_percent(in.V, in.F, r.V, r.F);
    std::printf("| %s | %s | %.3f | %d | %.3f | %.4f | %.2f | %.2f | %.2f | %.3f | %.3f | %.1f | %.3f |\n",
                name.c_str(), who, r.seconds, q.vertices, q.q_min, q.q_avg, q.angle_min, q.angle_min_avg, q.angle_max,
                q.small_angle_percent, q.ar_max, q.regular_percent, hd);
}

constexpr const char* kUsage = "usage: bench_remesh_cgal [--runs N] [--threads T] [--pipeline] [mesh.off ...]\n";

// The count after --runs or --threads; the whole argument must be a number.
int count_argument(const std::string& option, const char* value) {
    std::size_t end = 0;
    int n = 0;
    try {
        n = std::stoi(value, &end);
    } catch (const std::logic_error&) {
        end = 0;
    }
    if (end == 0 || value[end] != '\0')
        throw std::invalid_argument(option + " needs a whole number, not '" + value + "'");
    return n;
}

int run(int argc, char** argv) {
    std::vector<std::string> paths;
    int runs = 5;
    bool pipeline = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            std::printf("%s", kUsage);
            return 0;
        }
        if ((arg == "--runs" || arg == "--threads") && i + 1 == argc)
            throw std::invalid_argument(arg + " needs a number after it");
        if (arg == "--runs")
            runs = std::max(1, count_argument(arg, argv[++i]));
        else if (arg == "--threads")
            lwr::set_max_threads(std::max(0, count_argument(arg, argv[++i])));
        else if (arg == "--pipeline")
            pipeline = true;
        else if (arg.rfind("-", 0) == 0)
            throw std::invalid_argument("unknown option '" + arg + "'");
        else
            paths.push_back(arg);
    }
    std::printf("ours: %s, threads: %d\n\n", pipeline ? "the whole pipeline" : "RAR", lwr::max_threads());
    if (paths.empty())
        for (const auto& entry : std::filesystem::directory_iterator(LWR_MESH_DIR))
            if (entry.path().extension() == ".off") paths.push_back(entry.path().string());
    std::sort(paths.begin(), paths.end());
    std::printf(
        "| mesh | method | seconds | V | Q_min | Q_avg | theta_min | theta_min_avg | theta_max | <30 %% | AR_max | "
        "regular %% | Hausdorff %% |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::vector<std::string> ratios;
    for (const auto& path : paths) {
        const lwr::MeshArrays in = lwr::read_mesh(path);
        const std::string name = std::filesystem::path(path).stem().string();
        const std::vector<lwr::Curve> curves = pipeline ? section_curve(in) : std::vector<lwr::Curve>();
        double length = mean_edge_length(in);
        if (pipeline) {
            // CGAL's edges come out shorter than the length asked for: two untimed runs scale it
            // so that CGAL makes as many vertices as ours.
            const Run calibration = run_pipeline(in, curves);
            for (int i = 0; i < 2; ++i)
                length *= std::sqrt(static_cast<double>(run_cgal(in, length).V.rows()) / calibration.V.rows());
        }
        Run ours, cgal;
        std::vector<double> t_ours, t_cgal, ratio;
        for (int r = 0; r < runs; ++r) {
            ours = pipeline ? run_pipeline(in, curves) : run_ours(in, length);
            cgal = run_cgal(in, length);
            t_ours.push_back(ours.seconds);
            t_cgal.push_back(cgal.seconds);
            ratio.push_back(ours.seconds / cgal.seconds);
        }
        ours.seconds = median(t_ours);
        cgal.seconds = median(t_cgal);
        print_row(name, "ours", ours, in);
        print_row(name, "CGAL", cgal, in);
        const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s: %.2f (%.2f-%.2f)", name.c_str(), median(ratio), *lo, *hi);
        ratios.push_back(buf);
    }
    std::printf("\ntime ours / CGAL, median of %d runs (min-max):", runs);
    for (const auto& r : ratios) std::printf(" %s;", r.c_str());
    std::printf("\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_remesh_cgal: %s\n%s", e.what(), kUsage);
        return 2;
    }
}
