#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "mesh/surface_mesh.h"
#include "mesh/validate.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "python/progress.h"
#include "remeshing/small_angle_removal.h"
#include "spatial/aabb_tree.h"

#include <optional>

namespace lwr::python {

void bind_small_angles(py::module_& m) {
    m.def(
        "remove_small_angles",
        [](const py::handle& V_, const py::handle& F_, const py::object& labels_, const py::object& options_,
           const py::object& reference_, const py::object& locked_, const py::object& progress_,
           const py::kwargs& kwargs) {
            const auto [V, F] = to_mesh_arrays(V_, F_);
            std::optional<Labels> labels;
            if (!labels_.is_none()) labels = to_labels(labels_, static_cast<int>(F.rows()));
            const std::optional<MeshArrays> reference = to_reference(reference_);
            std::vector<int> locked;
            if (!locked_.is_none()) locked = to_indices(locked_, static_cast<int>(V.rows()), "locked_vertices");
            if (!options_.is_none() && !py::isinstance<SmallAngleOptions>(options_))
                throw py::type_error("options must be a core.SmallAngleOptions or None");
            py::object o = py::cast(options_.is_none() ? SmallAngleOptions{} : options_.cast<SmallAngleOptions>());
            apply_kwargs(kwargs, {o}, "remove_small_angles");
            SmallAngleOptions options = o.cast<SmallAngleOptions>();
            validate(options);  // before the reference's tree is built
            options.progress = wrap_progress(progress_);
            SmallAngleReport report;
            SurfaceMesh mesh;
            {
                py::gil_scoped_release release;
                mesh = validated_mesh(V, F, "remove_small_angles");
                if (labels) mesh.set_labels(*labels);
                for (int v : locked) mesh.set_locked(v, true);
                const Points& V0 = reference ? reference->V : V;
                const AabbTree tree(V0, reference ? reference->F : F);
                if (reference) options.reference_points = V0;  // as segment_remesh(): where V0 is finer than V
                options.max_error = resolve_max_error(options.max_error, bounding_box_diagonal(V0));
                report = remove_small_angles(mesh, tree, options);
            }
            py::object labels_out = py::none();
            if (labels) labels_out = py::cast(mesh.labels());
            return py::make_tuple(py::cast(mesh.points()), py::cast(mesh.faces()), labels_out, to_dict(report));
        },
        py::arg("V"), py::arg("F"), py::arg("labels") = py::none(), py::arg("options") = py::none(), py::kw_only(),
        py::arg("reference") = py::none(), py::arg("locked_vertices") = py::none(), py::arg("progress") = py::none(),
        "Phase 2 of the paper's remeshing: remove_small_angles(V, F, labels=None,\n"
        "options=SmallAngleOptions(), *, reference, locked_vertices, progress, **fields); fields\n"
        "(SmallAngleOptions' names, min_angle / max_angle for the *_deg ones; None = the default)\n"
        "override those of options. Removes every angle below min_angle_deg, then every\n"
        "one above max_angle_deg (180 turns that off; report['wide_after'] counts those left), with local\n"
        "collapses, flips, relocations and splits, staying within max_error (default 0.2% of the\n"
        "reference's bounding-box diagonal) of reference = (V0, F0) (default: the input itself).\n"
        "A quality pass follows: quality_sweeps sweeps of flips and relocations raising the summed\n"
        "triangle quality, then the worst faces' (raising the smallest), each keeping every angle\n"
        "in [min_angle, max_angle] and 0.7 of the error bound; report['quality_moves']; 0 -> none.\n"
        "Locked vertices stay; borders keep their shape. Returns (V, F, labels, report); labels is\n"
        "None when none were given; report['bad_after'] says how many bad triangles remain.");
}

}  // namespace lwr::python
