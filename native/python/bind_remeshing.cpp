#include "measures/triangle_quality.h"
#include "mesh/creases.h"
#include "mesh/validate.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "python/progress.h"
#include "remeshing/remeshing.h"
#include "remeshing/segment_remeshing.h"

#include <cmath>
#include <limits>
#include <string>

namespace lwr::python {

namespace {

//! None -> 0 (the option's default); else a positive finite number.
double positive_or_default(const py::object& value, const char* what) {
    if (value.is_none()) return 0.0;
    const double x = value.cast<double>();
    if (!(x > 0) || !std::isfinite(x)) throw py::value_error(std::string(what) + " must be a positive number");
    return x;
}

}  // namespace

void bind_remeshing(py::module_& m) {
    // The defaults, so that front ends show the core's values instead of copies of them.
    m.attr("DEFAULT_MIN_ANGLE") = kSmallAngleDeg;
    m.attr("DEFAULT_MAX_ANGLE") = kDefaultMaxAngleDeg;
    m.attr("DEFAULT_CREASE_ANGLE") = kDefaultCreaseAngleDeg;
    m.attr("DEFAULT_MAX_ERROR_FRACTION") = kDefaultMaxErrorFraction;
    m.def(
        "remesh",
        [](const py::handle& V_, const py::handle& F_, const py::object& labels_,
           const std::string& mode, const py::object& target_edge_length,
           const py::object& target_vertices, const py::object& tolerance,
           const py::object& min_edge_length, const py::object& max_edge_length, int iterations,
           const py::object& locked_vertices, const py::object& feature_angle,
           bool segment_phase, double min_angle, double max_angle, const py::object& max_error,
           int quality_sweeps, bool return_report, const py::object& progress) {
            Points V = to_points(V_);
            const int n = static_cast<int>(V.rows());
            Faces F = to_faces(F_, n);
            RemeshOptions opt;
            if (mode == "uniform") opt.mode = RemeshOptions::Mode::Uniform;
            else if (mode == "adaptive") opt.mode = RemeshOptions::Mode::Adaptive;
            else throw py::value_error("mode must be 'uniform' or 'adaptive', got '" + mode + "'");
            opt.target_edge_length = positive_or_default(target_edge_length, "target_edge_length");
            if (!target_vertices.is_none()) {
                const long t = target_vertices.cast<long>();
                if (t < 1 || t > 20000000) throw py::value_error("target_vertices must be in [1, 2e7]");
                opt.target_vertices = static_cast<int>(t);
            }
            opt.tolerance = positive_or_default(tolerance, "tolerance");
            opt.min_edge_length = positive_or_default(min_edge_length, "min_edge_length");
            opt.max_edge_length = positive_or_default(max_edge_length, "max_edge_length");
            if (opt.min_edge_length > 0 && opt.max_edge_length > 0 && opt.min_edge_length > opt.max_edge_length)
                throw py::value_error("min_edge_length must not exceed max_edge_length");
            if (iterations < 1 || iterations > 1000) throw py::value_error("iterations must be in [1, 1000]");
            opt.iterations = iterations;
            if (!feature_angle.is_none()) {
                const double a = feature_angle.cast<double>();
                if (!(a >= 0 && a < 180)) throw py::value_error("feature_angle must be in [0, 180) degrees");
                opt.feature_angle_deg = a;
            } else if (segment_phase) {
                opt.feature_angle_deg = kDefaultCreaseAngleDeg;
            }
            const Labels labels = labels_.is_none() ? Labels(Labels::Zero(F.rows()))
                                                    : to_labels(labels_, static_cast<int>(F.rows()));
            const std::vector<int> locked = locked_vertices.is_none()
                                                ? std::vector<int>()
                                                : to_indices(locked_vertices, n, "locked_vertices");
            SmallAngleOptions angles;
            if (!(min_angle > 0 && min_angle < 60))
                throw py::value_error("min_angle must be in (0, 60) degrees");
            angles.min_angle_deg = min_angle;
            angles.max_angle_deg = checked_max_angle(max_angle);
            angles.quality_sweeps = checked_quality_sweeps(quality_sweeps);
            // One bound for both phases; infinity turns RAR's error control off.
            if (!max_error.is_none() && std::isinf(max_error.cast<double>()) && max_error.cast<double>() > 0)
                opt.max_error = angles.max_error = std::numeric_limits<double>::infinity();
            else
                opt.max_error = angles.max_error = positive_or_default(max_error, "max_error");
            opt.progress = wrap_progress(progress);
            // Phase 1 reports [0, 0.5], phase 2 [0.5, 1] when both run.
            if (segment_phase && opt.progress) {
                const Progress whole = opt.progress;
                opt.progress = [whole](double f) { return whole(0.5 * f); };
                angles.progress = [whole](double f) { return whole(0.5 + 0.5 * f); };
            }
            SegmentRemeshReport report;
            Points Vo;
            Faces Fo;
            Labels Lo;
            {
                py::gil_scoped_release release;
                SurfaceMesh mesh = validated_mesh(V, F, "remesh");
                V = Points();  // the mesh holds the input now
                F = Faces();
                mesh.set_labels(labels);
                for (int v : locked) mesh.set_locked(v, true);
                if (segment_phase) report = segment_remesh(mesh, opt, angles);
                else report.remesh = remesh_in_place(mesh, opt);  // dropped on a throw
                Vo = mesh.points();
                Fo = mesh.faces();
                Lo = mesh.labels();
            }
            py::tuple result = py::make_tuple(py::cast(std::move(Vo)), py::cast(std::move(Fo)),
                                              py::array_t<int32_t>(Lo.size(), Lo.data()));
            if (!return_report) return py::object(result);
            py::dict d;
            const RemeshReport& r = report.remesh;
            d["iterations_done"] = r.iterations_done;
            d["target_edge_length"] = r.target_edge_length;
            d["tolerance"] = r.tolerance;
            d["min_edge_length"] = r.min_edge_length;
            d["max_edge_length"] = r.max_edge_length;
            d["input_vertices"] = r.input_vertices;
            d["output_vertices"] = r.output_vertices;
            d["target_vertices"] = opt.target_vertices;
            d["vertex_goal"] = r.vertex_goal;
            d["constrained_edges"] = r.constrained_edges;
            d["fixed_vertices"] = r.fixed_vertices;
            d["rar_min_angle"] = r.min_angle;
            d["rar_seconds"] = r.seconds;
            d["max_error"] = r.max_error;
            d["rar_measured_error"] = r.measured_error;
            d["rar_samples_over_target"] = r.samples_over_target;
            d["rar_vertex_cap_reached"] = r.vertex_cap_reached;
            d["small_angles"] = segment_phase ? py::object(to_dict(report.angles)) : py::object(py::none());
            d["degenerate_removed"] = report.degenerate.removed;
            d["degenerate_left"] = report.degenerate.left;
            d["seconds"] = segment_phase ? report.seconds : report.remesh.seconds;
            return py::object(py::make_tuple(result[0], result[1], result[2], d));
        },
        py::arg("V"), py::arg("F"), py::arg("labels") = py::none(), py::kw_only(),
        py::arg("mode") = "uniform", py::arg("target_edge_length") = py::none(),
        py::arg("target_vertices") = py::none(), py::arg("tolerance") = py::none(),
        py::arg("min_edge_length") = py::none(), py::arg("max_edge_length") = py::none(),
        py::arg("iterations") = 10, py::arg("locked_vertices") = py::none(),
        py::arg("feature_angle") = py::none(), py::arg("segment_phase") = false,
        py::arg("min_angle") = kSmallAngleDeg, py::arg("max_angle") = kDefaultMaxAngleDeg,
        py::arg("max_error") = py::none(), py::arg("quality_sweeps") = SmallAngleOptions{}.quality_sweeps,
        py::arg("return_report") = false, py::arg("progress") = py::none(),
        "Isotropic remeshing after Dunyach et al. 2013 (RAR), uniform or curvature-adaptive.\n"
        "feature_angle (degrees, 0 = none; default none, or 80 with segment_phase): edges whose\n"
        "faces' normals differ by more are creases, kept by RAR (phase 1).\n"
        "Locked vertices stay bit-identical; label boundaries, borders and (feature_angle) sharp\n"
        "edges are kept. segment_phase=True runs the paper's two phases: RAR with the segment\n"
        "boundaries locked, then the global removal of every angle below min_angle (degrees), and\n"
        "after those of every angle above max_angle (180 turns that off), and quality_sweeps\n"
        "sweeps of the quality pass (see remove_small_angles).\n"
        "max_error bounds the distance to the input (default 0.2% of its bbox diagonal) in both\n"
        "phases: RAR measures it every iteration (input vertices and edge midpoints against the\n"
        "remesh) and shortens the edges where it is exceeded, graded and, with target_vertices,\n"
        "keeping the count unless the bound needs more vertices (report['vertex_goal'], at most\n"
        "4 * target_vertices); phase 2 accepts only operations within it. max_error=float('inf')\n"
        "turns the bound off (plain RAR, phase 2 unbounded). progress(fraction) returning False raises\n"
        "Cancelled. Returns (V, F, labels), plus a report dict with return_report=True\n"
        "(report['small_angles']['bad_after'] = bad triangles left; report['max_error'] = the\n"
        "bound; report['rar_measured_error'] = the largest sampled distance at RAR's last\n"
        "measurement, report['rar_samples_over_target'] the samples then above 0.4 * max_error).");
}

}  // namespace lwr::python
