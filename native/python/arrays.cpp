#include "python/arrays.h"

#include "mesh/validate.h"

#include <sstream>
#include <string>

namespace lwr::python {

namespace {

std::string shape_of(const py::array& a) {
    std::ostringstream s;
    s << '(';
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
    s << (a.ndim() == 1 ? ",)" : ")");
    return s.str();
}

py::array as_array(const py::handle& obj, const char* what) {
    try {
        return py::array::ensure(obj) ? py::reinterpret_borrow<py::array>(py::array::ensure(obj))
                                      : py::array(py::module_::import("numpy").attr("asarray")(obj));
    } catch (const py::error_already_set&) {
        throw py::value_error(std::string(what) + " is not convertible to an array");
    }
}

void require_shape(const py::array& a, int ndim, py::ssize_t cols, const char* what) {
    if (a.ndim() != ndim || (ndim == 2 && a.shape(1) != cols)) {
        std::string want = ndim == 2 ? "an (n, " + std::to_string(cols) + ") array" : "a 1-D array";
        throw py::value_error(std::string(what) + " must be " + want + ", got shape " + shape_of(a));
    }
}

// Integer arrays are read as int64 and range-checked, so a huge index never wraps to a valid one.
py::array_t<int64_t, py::array::c_style> as_int64(const py::array& a, const char* what) {
    const char kind = a.dtype().kind();
    if (kind != 'i' && kind != 'u' && !(a.size() == 0))
        throw py::value_error(std::string(what) + " must be an integer array, got dtype " +
                              std::string(py::str(a.dtype())));
    return py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

void check_index(int64_t value, int n, const char* what, py::ssize_t row) {
    if (value < 0 || value >= n) {
        std::ostringstream s;
        s << what << '[' << row << "]: vertex index " << value << " out of range (" << n << " vertices)";
        throw py::value_error(s.str());
    }
}

}  // namespace

Points to_points(const py::handle& obj, const char* what) {
    const py::array a = as_array(obj, what);
    require_shape(a, 2, 3, what);
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw py::value_error(std::string(what) + " must be a real array, got dtype " +
                              std::string(py::str(a.dtype())));
    const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    const py::ssize_t n = d.shape(0);
    Points V(n, 3);
    std::copy(d.data(), d.data() + 3 * n, V.data());
    for (py::ssize_t i = 0; i < n; ++i)
        if (!is_valid_position(V.row(i).transpose()))
            throw py::value_error(std::string(what) + ": " + position_problem(V.row(i).transpose(), i));
    return V;
}

Faces to_faces(const py::handle& obj, int n_vertices, const char* what) {
    const py::array a = as_array(obj, what);
    require_shape(a, 2, 3, what);
    const auto d = as_int64(a, what);
    const py::ssize_t m = d.shape(0);
    Faces F(m, 3);
    const int64_t* p = d.data();
    for (py::ssize_t i = 0; i < m; ++i)
        for (int k = 0; k < 3; ++k) {
            check_index(p[3 * i + k], n_vertices, what, i);
            F(i, k) = static_cast<int>(p[3 * i + k]);
        }
    return F;
}

MeshArrays to_mesh_arrays(const py::handle& V, const py::handle& F) {
    MeshArrays a{to_points(V), Faces()};
    a.F = to_faces(F, static_cast<int>(a.V.rows()));
    return a;
}

std::optional<MeshArrays> to_reference(const py::object& obj) {
    if (obj.is_none()) return std::nullopt;
    if (!py::isinstance<py::tuple>(obj) && !py::isinstance<py::list>(obj))
        throw py::value_error("reference: expected a (V0, F0) tuple");
    const py::tuple ref(obj);
    if (ref.size() != 2) throw py::value_error("reference: expected a (V0, F0) tuple");
    MeshArrays r{to_points(ref[0], "reference V0"), Faces()};
    r.F = to_faces(ref[1], static_cast<int>(r.V.rows()), "reference F0");
    if (r.F.rows() == 0) throw py::value_error("reference F0: the reference has no faces");
    return r;
}

Labels to_labels(const py::handle& obj, int n_faces, const char* what) {
    const py::array a = as_array(obj, what);
    require_shape(a, 1, 0, what);
    if (a.shape(0) != n_faces)
        throw py::value_error(std::string(what) + " has " + std::to_string(a.shape(0)) + " values for " +
                              std::to_string(n_faces) + " faces");
    const auto d = as_int64(a, what);
    Labels L(n_faces);
    for (int i = 0; i < n_faces; ++i) {
        const int64_t v = d.data()[i];
        if (v < 0 || v > 1'000'000'000)
            throw py::value_error(std::string(what) + '[' + std::to_string(i) + "]: label " + std::to_string(v) +
                                  " must be in [0, 1e9]");
        L[i] = static_cast<int>(v);
    }
    return L;
}

Vec3 to_vec3(const py::handle& obj, const char* what) {
    const py::array a = as_array(obj, what);
    if (a.ndim() != 1 || a.shape(0) != 3)
        throw py::value_error(std::string(what) + " must be 3 numbers, got shape " + shape_of(a));
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw py::value_error(std::string(what) + " must be real numbers, got dtype " +
                              std::string(py::str(a.dtype())));
    const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    const Vec3 v(d.data()[0], d.data()[1], d.data()[2]);
    if (!v.allFinite()) throw py::value_error(std::string(what) + " is not finite");
    return v;
}

std::vector<int> to_indices(const py::handle& obj, int n_vertices, const char* what) {
    const py::array a = as_array(obj, what);
    require_shape(a, 1, 0, what);
    const auto d = as_int64(a, what);
    std::vector<int> out(static_cast<size_t>(d.shape(0)));
    for (py::ssize_t i = 0; i < d.shape(0); ++i) {
        check_index(d.data()[i], n_vertices, what, i);
        out[static_cast<size_t>(i)] = static_cast<int>(d.data()[i]);
    }
    return out;
}

}  // namespace lwr::python
