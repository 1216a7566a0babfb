#include "mesh/validate.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "python/progress.h"
#include "remeshing/remeshing.h"
#include "remeshing/segment_remeshing.h"

#include <functional>
#include <optional>
#include <string>

namespace lwr::python {

namespace {

//! Copy of \p given (None: \p fallback) as a Python object, for apply_kwargs.
template <class Options>
py::object options_or(const py::object& given, const Options& fallback, const char* what) {
    if (given.is_none()) return py::cast(fallback);
    if (!py::isinstance<Options>(given))
        throw py::type_error(std::string(what) + " must be a core." +
                             py::str(py::type::handle_of<Options>().attr("__name__")).cast<std::string>() + " or None");
    return py::cast(given.cast<Options>());
}

//! Runs \p run on the mesh (V, F, labels, locked) without the GIL; (V, F, labels) after it, plus
//! \p report_of(report) when \p return_report.
template <class Report>
py::object run_on_mesh(const py::handle& V_, const py::handle& F_, const py::object& labels_, const py::object& locked_,
                       const char* what, const std::function<Report(SurfaceMesh&)>& run, bool return_report,
                       const std::function<py::dict(const Report&)>& report_of) {
    Points V = to_points(V_);
    const int n = static_cast<int>(V.rows());
    Faces F = to_faces(F_, n);
    const Labels labels =
        labels_.is_none() ? Labels(Labels::Zero(F.rows())) : to_labels(labels_, static_cast<int>(F.rows()));
    const std::vector<int> locked = locked_.is_none() ? std::vector<int>() : to_indices(locked_, n, "locked_vertices");
    Report report;
    Points Vo;
    Faces Fo;
    Labels Lo;
    {
        py::gil_scoped_release release;
        SurfaceMesh mesh = validated_mesh(V, F, what);
        V = Points();  // the mesh holds the input now
        F = Faces();
        mesh.set_labels(labels);
        for (int v : locked) mesh.set_locked(v, true);
        report = run(mesh);
        Vo = mesh.points();
        Fo = mesh.faces();
        Lo = mesh.labels();
    }
    py::tuple result =
        py::make_tuple(py::cast(std::move(Vo)), py::cast(std::move(Fo)), py::array_t<int32_t>(Lo.size(), Lo.data()));
    if (!return_report) return std::move(result);
    return py::make_tuple(result[0], result[1], result[2], report_of(report));
}

const char* const kRemeshDoc =
    "Isotropic remeshing after Dunyach et al. 2013 (RAR, phase 1 of the paper) alone, uniform or\n"
    "curvature-adaptive: remesh(V, F, labels=None, options=RemeshOptions(), *, locked_vertices,\n"
    "return_report, progress, **fields); fields (RemeshOptions' names; feature_angle for\n"
    "feature_angle_deg; None = the default) override those of options.\n"
    "Locked vertices stay bit-identical; label boundaries, borders and (feature_angle_deg) sharp\n"
    "edges are kept. max_error bounds the distance to the input (default 0.2% of its bbox\n"
    "diagonal): RAR measures it every iteration (input vertices and edge midpoints against the\n"
    "remesh) and shortens the edges where it is exceeded, graded and, with target_vertices,\n"
    "keeping the count unless the bound needs more vertices (report['vertex_goal'], at most\n"
    "4 * target_vertices). max_error=inf turns the bound off (plain RAR). progress(fraction)\n"
    "returning False raises Cancelled. ValueError names a bad option. Returns (V, F, labels),\n"
    "plus a report dict with return_report=True (report['max_error'] = the bound;\n"
    "report['rar_measured_error'] = the largest sampled distance at the last measurement,\n"
    "report['rar_samples_over_target'] the samples then above 0.4 * max_error).";

const char* const kSegmentRemeshDoc =
    "The paper's two-phase remeshing of a segmented mesh: segment_remesh(V, F, labels=None, *,\n"
    "phase1=RemeshOptions(feature_angle_deg=DEFAULT_CREASE_ANGLE), phase2=SmallAngleOptions(),\n"
    "reference, locked_vertices, return_report, progress, **fields). Phase 1 is RAR with the segment\n"
    "boundaries locked, phase 2 the global removal of every angle below min_angle_deg, then of\n"
    "every angle above max_angle_deg (180 turns that off), and quality_sweeps sweeps of the\n"
    "quality pass (see remove_small_angles), within phase2.max_error of reference = (V0, F0)\n"
    "(default: the input itself; pass the unsegmented mesh when V, F is core.segment's result,\n"
    "which may lie off it; the default max_error is 0.2% of its bbox diagonal). The features\n"
    "(corners, creases) are those of V, F.\n"
    "fields: the options' names (feature_angle, min_angle, max_angle for the *_deg ones; None =\n"
    "the default) override those of phase1 / phase2; max_error sets both phases' bound\n"
    "(inf: plain RAR, phase 2 unbounded). progress: phase 1 reports [0, 0.5], phase 2 [0.5, 1];\n"
    "False raises Cancelled. ValueError names a bad option. Returns (V, F, labels), plus a\n"
    "report dict with return_report=True (RAR's keys as remesh's, report['small_angles'] phase\n"
    "2's, e.g. ['bad_after'] = bad triangles left; degenerate_removed/left: the degenerate\n"
    "faces removed at the end).";

}  // namespace

void bind_remeshing(py::module_& m) {
    m.def(
        "remesh",
        [](const py::handle& V, const py::handle& F, const py::object& labels, const py::object& options,
           const py::object& locked, bool return_report, const py::object& progress, const py::kwargs& kwargs) {
            py::object o = options_or(options, RemeshOptions{}, "options");
            apply_kwargs(kwargs, {o}, "remesh");
            RemeshOptions opt = o.cast<RemeshOptions>();
            opt.progress = wrap_progress(progress);
            return run_on_mesh<RemeshReport>(
                V, F, labels, locked, "remesh",
                [&](SurfaceMesh& mesh) { return remesh_in_place(mesh, opt); },  // dropped on a throw
                return_report,
                [&](const RemeshReport& r) {
                    // The keys of segment_remesh's report, so that one reader serves both.
                    SegmentRemeshReport whole;
                    whole.remesh = r;
                    whole.seconds = r.seconds;
                    py::dict d = to_dict(whole);
                    d["small_angles"] = py::none();
                    d["target_vertices"] = opt.target_vertices;
                    return d;
                });
        },
        py::arg("V"), py::arg("F"), py::arg("labels") = py::none(), py::arg("options") = py::none(), py::kw_only(),
        py::arg("locked_vertices") = py::none(), py::arg("return_report") = false, py::arg("progress") = py::none(),
        kRemeshDoc);

    m.def(
        "segment_remesh",
        [](const py::handle& V, const py::handle& F, const py::object& labels, const py::object& phase1,
           const py::object& phase2, const py::object& reference_, const py::object& locked, bool return_report,
           const py::object& progress, const py::kwargs& kwargs) {
            const std::optional<MeshArrays> reference = to_reference(reference_);
            RemeshOptions pipeline_rar;
            pipeline_rar.feature_angle_deg = kDefaultCreaseAngleDeg;
            py::object o1 = options_or(phase1, pipeline_rar, "phase1");
            py::object o2 = options_or(phase2, SmallAngleOptions{}, "phase2");
            apply_kwargs(kwargs, {o1, o2}, "segment_remesh");
            RemeshOptions rar = o1.cast<RemeshOptions>();
            SmallAngleOptions angles = o2.cast<SmallAngleOptions>();
            if (const Progress whole = wrap_progress(progress)) {
                rar.progress = [whole](double f) { return whole(0.5 * f); };
                angles.progress = [whole](double f) { return whole(0.5 + 0.5 * f); };
            }
            return run_on_mesh<SegmentRemeshReport>(
                V, F, labels, locked, "segment_remesh",
                [&](SurfaceMesh& mesh) { return segment_remesh(mesh, rar, angles, reference ? &*reference : nullptr); },
                return_report,
                [&](const SegmentRemeshReport& r) {
                    py::dict d = to_dict(r);
                    d["target_vertices"] = rar.target_vertices;
                    return d;
                });
        },
        py::arg("V"), py::arg("F"), py::arg("labels") = py::none(), py::kw_only(), py::arg("phase1") = py::none(),
        py::arg("phase2") = py::none(), py::arg("reference") = py::none(), py::arg("locked_vertices") = py::none(),
        py::arg("return_report") = false, py::arg("progress") = py::none(), kSegmentRemeshDoc);
}

}  // namespace lwr::python
