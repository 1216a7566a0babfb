// Turns fuzzer bytes into small meshes and choices, shared by the fuzz targets.
#pragma once

#include "mesh/primitives.h"
#include "mesh/surface_mesh.h"
#include "mesh/types.h"

#include <cstdio>
#include <cstdlib>
#include <string>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace lwr::fuzz {

class Bytes {
public:
    Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
    bool empty() const { return pos_ >= size_; }
    uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
    int index(int n) { return n > 0 ? byte() % n : 0; }
    double unit() { return byte() / 255.0; }

private:
    const uint8_t* data_;
    size_t size_;
    size_t pos_ = 0;
};

//! Up to 16 vertices on a small lattice (so coincident and collinear points happen) and up to 32
//! faces with arbitrary indices, some of them out of range or repeated on purpose.
inline void small_mesh(Bytes& in, Points& V, Faces& F) {
    const int nv = 3 + in.index(14);
    const int nf = 1 + in.index(32);
    V.resize(nv, 3);
    for (int v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k) V(v, k) = static_cast<double>(in.index(5));
    F.resize(nf, 3);
    for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) F(f, k) = in.index(nv + 1);  // nv itself is out of range
}

//! A valid small mesh, so the fuzzer gets past validation: a primitive (icosphere, grid, box,
//! cylinder, torus, or two loose icospheres) with byte-driven vertex jitter (folds and near-
//! degenerate triangles happen) and up to 8 link-condition-safe edge collapses.
inline void valid_mesh(Bytes& in, Points& V, Faces& F) {
    MeshArrays m;
    switch (in.index(6)) {
        case 0:
            m = icosphere(in.index(2));
            break;
        case 1:
            m = grid(1 + in.index(5), 1 + in.index(5));
            break;
        case 2:
            m = box(1 + in.index(2));
            break;
        case 3:
            m = cylinder(1, 1 + in.unit(), 3 + in.index(6), 1 + in.index(3));
            break;
        case 4:
            m = torus(1, 0.3 + 0.5 * in.unit(), 3 + in.index(6), 3 + in.index(5));
            break;
        default: {
            const MeshArrays a = icosphere(in.index(2));
            m.V.resize(2 * a.V.rows(), 3);
            m.F.resize(2 * a.F.rows(), 3);
            m.V << a.V, a.V.rowwise() + Vec3(3, 0, 0).transpose();
            m.F << a.F, a.F.array() + static_cast<int>(a.V.rows());
        }
    }
    const double amplitude = 0.4 * in.unit();
    const int jittered = in.index(static_cast<int>(m.V.rows()) + 1);
    for (int i = 0; i < jittered && !in.empty(); ++i) {
        const int v = in.index(static_cast<int>(m.V.rows()));
        for (int k = 0; k < 3; ++k) m.V(v, k) += amplitude * (in.unit() - 0.5);
    }
    SurfaceMesh mesh = SurfaceMesh::from_arrays(m.V, m.F);
    for (int i = in.index(9); i > 0 && !in.empty(); --i) {
        const int h = in.index(mesh.halfedges_size());
        if (!mesh.is_deleted_edge(h / 2) && mesh.is_collapse_ok(h) && mesh.n_faces() > 8) mesh.collapse(h);
    }
    mesh.garbage_collection();
    V = mesh.points();
    F = mesh.faces();
}

//! Up to `max` control vertices; repeats and neighbours happen on purpose.
inline std::vector<int> control_vertices(Bytes& in, int n_vertices, int max) {
    std::vector<int> c(static_cast<size_t>(1 + in.index(max)));
    for (int& v : c) v = in.index(n_vertices);
    return c;
}

//! Aborts (a fuzzer finding) when a result mesh breaks an invariant.
inline void require_valid(const SurfaceMesh& mesh, bool labels, const char* after) {
    const std::string err = mesh.check_invariants(labels);
    if (!err.empty()) {
        std::fprintf(stderr, "invariant broken after %s: %s\n", after, err.c_str());
        std::abort();
    }
}

//! (V, F) as a SurfaceMesh with 1-3 random face labels and up to 3 locked vertices.
inline SurfaceMesh labelled_mesh(Bytes& in, const Points& V, const Faces& F) {
    SurfaceMesh mesh = SurfaceMesh::from_arrays(V, F);
    Labels labels(mesh.n_faces());
    const int n_labels = 1 + in.index(3);
    for (int f = 0; f < labels.size(); ++f) labels[f] = in.index(n_labels);
    mesh.set_labels(labels);
    for (int i = in.index(4); i > 0; --i) mesh.set_locked(in.index(mesh.n_vertices()), true);
    return mesh;
}

}  // namespace lwr::fuzz
