#include "measures/triangle_quality.h"
#include "mesh/orientation.h"
#include "mesh/primitives.h"
#include "mesh/repair.h"
#include "mesh/surface_mesh.h"
#include "mesh/transfer.h"
#include "mesh/validate.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "spatial/aabb_tree.h"

namespace lwr::python {

namespace {

py::tuple to_python(MeshArrays&& m) { return py::make_tuple(py::cast(std::move(m.V)), py::cast(std::move(m.F))); }

}  // namespace

void bind_mesh(py::module_& m) {
    m.def(
        "check_mesh",
        [](const py::handle& V_, const py::handle& F_) {
            const auto [V, F] = to_mesh_arrays(V_, F_);
            std::vector<int> degenerate;
            {
                py::gil_scoped_release release;
                const SurfaceMesh mesh = validated_mesh(V, F, "check_mesh");
                const std::string err = mesh.check_invariants();
                if (!err.empty()) throw std::invalid_argument(err);
                degenerate = degenerate_faces(V, F);
            }
            return py::array_t<int32_t>(degenerate.size(), degenerate.data());
        },
        py::arg("V"), py::arg("F"),
        "Raise ValueError naming what is wrong if (V, F) is not a valid oriented manifold "
        "triangle mesh. Returns the indices of its degenerate faces (smallest angle below\n"
        "DEGENERATE_ANGLE degrees: no area to speak of), empty when there are none; they are\n"
        "valid input, and no output of segment_remesh() has one.");
    m.attr("DEGENERATE_ANGLE") = kDegenerateAngleDeg;

    m.def(
        "orient_faces",
        [](const py::handle& V_, const py::handle& F_) {
            const Points V = to_points(V_);
            Faces F = to_faces(F_, static_cast<int>(V.rows()));
            OrientReport report;
            {
                py::gil_scoped_release release;
                report = orient_faces(F, static_cast<int>(V.rows()));
            }
            return py::make_tuple(py::cast(std::move(F)), report.flipped);
        },
        py::arg("V"), py::arg("F"),
        "The documented repair for inconsistent orientation: (F2, flipped), F2 a copy of F with "
        "faces reversed so that neighbours agree; each connected part keeps the orientation of "
        "most of its faces. Raises ValueError for a non-manifold edge or a non-orientable part.");

    m.def(
        "split_nonmanifold_vertices",
        [](const py::handle& V_, const py::handle& F_) {
            Points V = to_points(V_);
            Faces F = to_faces(F_, static_cast<int>(V.rows()));
            int copies;
            {
                py::gil_scoped_release release;
                copies = split_nonmanifold_vertices(V, F);
            }
            return py::make_tuple(py::cast(std::move(V)), py::cast(std::move(F)), copies);
        },
        py::arg("V"), py::arg("F"),
        "The repair for parts that touch at a vertex (a non-manifold vertex): (V2, F2, copies), "
        "each further fan of faces around such a vertex given a copy of it appended to V2, so "
        "the indices of V stay valid. Edges with more than two faces are left as they are.");

    m.def(
        "icosphere", [](int level) { return to_python(icosphere(level)); }, py::arg("level"),
        "Unit sphere: icosahedron subdivided `level` times. Returns (V, F).");
    m.def(
        "torus", [](double R, double r, int n, int k) { return to_python(torus(R, r, n, k)); }, py::arg("R"),
        py::arg("r"), py::arg("n"), py::arg("m"));
    m.def(
        "cylinder", [](double r, double h, int n, int k) { return to_python(cylinder(r, h, n, k)); }, py::arg("r"),
        py::arg("h"), py::arg("n_around"), py::arg("n_up"));
    m.def(
        "box", [](int n) { return to_python(box(n)); }, py::arg("n"));
    m.def(
        "subdivide",
        [](const py::handle& V_, const py::handle& F_, int times) {
            MeshArrays a{to_points(V_), Faces()};
            a.F = to_faces(F_, static_cast<int>(a.V.rows()));
            {
                py::gil_scoped_release release;
                a = subdivide_midpoint(a, times);
            }
            return to_python(std::move(a));
        },
        py::arg("V"), py::arg("F"), py::arg("times") = 1,
        "Split every triangle into four at edge midpoints, `times` times.");
    m.def(
        "closest_faces",
        [](const py::handle& V_, const py::handle& F_, const py::handle& P_) {
            const auto [V, F] = to_mesh_arrays(V_, F_);
            const Points P = to_points(P_, "points");
            if (F.rows() == 0) throw std::invalid_argument("closest_faces: the mesh has no faces");
            py::gil_scoped_release release;
            const AabbTree tree(V, F);
            Eigen::VectorXi faces(P.rows());
            for (Eigen::Index i = 0; i < P.rows(); ++i) faces[i] = tree.closest_point(P.row(i).transpose()).face;
            return faces;
        },
        py::arg("V"), py::arg("F"), py::arg("points"),
        "Index of the face of (V, F) closest to each point (to carry face attributes over).");
    m.def(
        "transfer_corner_values",
        [](const py::handle& Vs_, const py::handle& Fs_, const py::handle& values_, const py::handle& V_,
           const py::handle& F_) {
            const Points Vs = to_points(Vs_, "Vs");
            const Faces Fs = to_faces(Fs_, static_cast<int>(Vs.rows()), "Fs");
            const auto [V, F] = to_mesh_arrays(V_, F_);
            const auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values_);
            if (!arr || arr.ndim() != 2)
                throw py::value_error(
                    "transfer_corner_values: values must be a 2-D array (one row per "
                    "source face corner)");
            const CornerValues values = Eigen::Map<const CornerValues>(arr.data(), arr.shape(0), arr.shape(1));
            CornerValues out;
            {
                py::gil_scoped_release release;
                out = transfer_corner_values(Vs, Fs, values, V, F);
            }
            return out;
        },
        py::arg("Vs"), py::arg("Fs"), py::arg("values"), py::arg("V"), py::arg("F"),
        "Values per face corner (row 3 f + j: corner j of triangle f) of the source (Vs, Fs) "
        "carried onto the corners of (V, F) by projection onto the source, interpolated "
        "barycentrically (UV maps and colours through a remesh). Returns (3 len(F), k).");
}

}  // namespace lwr::python
