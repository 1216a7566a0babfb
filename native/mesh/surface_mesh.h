// The one mesh type of the library: a half-edge triangle mesh with the per-element flags that
// every stage of the pipeline carries (face labels, vertex locks, edge features), and named
// per-element properties (properties.h) for an algorithm's own data.
//
// Modelled on pmp-library's SurfaceMesh, with plain int handles: halfedges come in pairs,
// so edge(h) = h / 2 and opposite(h) = h ^ 1. Border halfedges have face -1 and are linked into
// border loops, so circulating around any manifold vertex needs no special case.
#pragma once

#include "mesh/properties.h"
#include "mesh/types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lwr {

constexpr int kInvalid = -1;

class SurfaceMesh {
public:
    SurfaceMesh() = default;

    //! Builds the half-edge structure from arrays.
    //! \throw std::invalid_argument naming the face or vertex when an index is out of range, a
    //!        face repeats a vertex, two faces share a directed edge (inconsistent orientation or
    //!        a non-manifold edge), or a vertex is non-manifold. Unreferenced vertices are kept
    //!        as isolated vertices.
    static SurfaceMesh from_arrays(const Points& V, const Faces& F);

    //! Compact arrays of the live elements, in index order (deleted ones skipped).
    Points points() const;
    Faces faces() const;
    Labels labels() const;
    void set_labels(const Labels& labels);  //!< \pre labels.size() == number of live faces, in order

    // Element counts including deleted ones (the index ranges), and live counts.
    int vertices_size() const { return static_cast<int>(vpoint_.size()); }
    int halfedges_size() const { return static_cast<int>(hvertex_.size()); }
    int edges_size() const { return halfedges_size() / 2; }
    int faces_size() const { return static_cast<int>(fhalfedge_.size()); }
    int n_vertices() const { return vertices_size() - deleted_vertices_; }
    int n_edges() const { return edges_size() - deleted_edges_; }
    int n_faces() const { return faces_size() - deleted_faces_; }
    bool has_garbage() const { return deleted_vertices_ + deleted_edges_ + deleted_faces_ > 0; }

    bool is_deleted_vertex(int v) const { return vdeleted_[v]; }
    bool is_deleted_edge(int e) const { return edeleted_[e]; }
    bool is_deleted_face(int f) const { return fdeleted_[f]; }

    // Connectivity.
    static int opposite(int h) { return h ^ 1; }
    static int edge(int h) { return h >> 1; }
    static int halfedge_of_edge(int e, int i) { return 2 * e + i; }
    int to_vertex(int h) const { return hvertex_[h]; }
    int from_vertex(int h) const { return hvertex_[opposite(h)]; }
    int next(int h) const { return hnext_[h]; }
    int prev(int h) const { return hprev_[h]; }
    int face(int h) const { return hface_[h]; }
    //! Outgoing halfedge; the border one for a border vertex; -1 for an isolated vertex.
    int halfedge_of_vertex(int v) const { return vhalfedge_[v]; }
    int halfedge_of_face(int f) const { return fhalfedge_[f]; }
    //! Next outgoing halfedge around from_vertex(h), clockwise.
    int rotate_cw(int h) const { return next(opposite(h)); }
    //! Next outgoing halfedge around from_vertex(h), counter-clockwise.
    int rotate_ccw(int h) const { return opposite(prev(h)); }

    bool is_border_halfedge(int h) const { return hface_[h] == kInvalid; }
    bool is_border_edge(int e) const { return is_border_halfedge(2 * e) || is_border_halfedge(2 * e + 1); }
    bool is_border_vertex(int v) const {
        int h = vhalfedge_[v];
        return h == kInvalid || is_border_halfedge(h);
    }
    bool is_isolated(int v) const { return vhalfedge_[v] == kInvalid; }
    int valence(int v) const;
    //! The halfedge from v0 to v1, or -1.
    int find_halfedge(int v0, int v1) const;
    std::array<int, 3> face_vertices(int f) const;

    //! Calls fn(h) for every outgoing halfedge of v.
    template <class Fn>
    void for_each_outgoing(int v, Fn&& fn) const {
        const int h0 = vhalfedge_[v];
        if (h0 == kInvalid) return;
        int h = h0;
        do {
            fn(h);
            h = rotate_cw(h);
        } while (h != h0);
    }
    //! Calls fn(f) for every face incident to v.
    template <class Fn>
    void for_each_face_of_vertex(int v, Fn&& fn) const {
        for_each_outgoing(v, [&](int h) {
            if (!is_border_halfedge(h)) fn(face(h));
        });
    }

    // Geometry.
    const Vec3& position(int v) const { return vpoint_[v]; }
    void set_position(int v, const Vec3& p) { vpoint_[v] = p; }
    double edge_length(int e) const { return (vpoint_[hvertex_[2 * e]] - vpoint_[hvertex_[2 * e + 1]]).norm(); }
    Vec3 face_normal(int f) const;  //!< unit normal (zero for a degenerate face)
    double face_area(int f) const;
    Vec3 vertex_normal(int v) const;  //!< angle-weighted unit normal

    // Per-element flags carried through every operation.
    int label(int f) const { return flabel_[f]; }
    void set_label(int f, int label) { flabel_[f] = label; }
    bool is_locked(int v) const { return vlocked_[v]; }
    void set_locked(int v, bool locked) { vlocked_[v] = locked; }
    //! Constrained edge: a feature or segment boundary that remeshing must keep.
    bool is_feature(int e) const { return efeature_[e]; }
    void set_feature(int e, bool feature) { efeature_[e] = feature; }

    // Named per-element properties (properties.h), pmp-library's pattern: P is VertexProperty<T>,
    // HalfedgeProperty<T>, EdgeProperty<T> or FaceProperty<T>. They grow with the elements (new
    // ones take `value`), garbage_collection() compacts them like the elements, and a copy of the
    // mesh copies them. An algorithm adds its temporary ones and removes them when it is done.
    //! \throw std::logic_error if the mesh has a property of that name already.
    template <class P>
    P add_property(const std::string& name, typename P::value_type value = {}) {
        return properties(P::kind).template add<P>(name, std::move(value));
    }
    //! An invalid handle (false) if there is no such property of that type.
    template <class P>
    P get_property(const std::string& name) const {
        return properties(P::kind).template get<P>(name);
    }
    template <class P>
    void remove_property(P& p) {
        properties(P::kind).remove(p);
    }
    std::vector<std::string> property_names(Element kind) const { return properties(kind).names(); }

    // Topological operations. Each keeps the mesh valid when its is_*_ok() test passes.
    //! An interior edge whose flip would not create a duplicate edge.
    bool is_flip_ok(int e) const;
    void flip(int e);
    //! Inserts a new vertex at p on edge e and connects it to the opposite corners; the two
    //! halves keep the feature flag, new faces keep the label of the face they came from.
    //! Returns the new vertex.
    int split(int e, const Vec3& p);
    //! Link condition (pmp-library's is_collapse_ok): the collapse keeps the mesh manifold.
    //! Geometric checks (fold-over, lengths) are the caller's, see collapse_folds_over().
    bool is_collapse_ok(int h) const;
    //! Removes from_vertex(h), merging it into to_vertex(h) (which keeps its position).
    void collapse(int h);
    //! True if moving from_vertex(h) onto to_vertex(h) would flip or degenerate one of the
    //! surviving faces around from_vertex(h) (normal turning by more than max_angle_deg).
    bool collapse_folds_over(int h, double max_normal_angle_deg = 60.0) const;
    //! Marks every vertex that no face uses (a loose vertex) deleted; returns how many.
    int delete_isolated_vertices();
    //! Removes deleted elements and compacts the index ranges.
    void garbage_collection();

    //! Empty string if every invariant holds, else a description of the first one violated.
    //! Checks links, orientation, manifoldness, no duplicate edges, no dangling references,
    //! finite positions, and (when require_labels) labels >= 0.
    std::string check_invariants(bool require_labels = false) const;

private:
    int new_vertex(const Vec3& p);
    int new_edge(int from, int to);  //!< returns the halfedge from -> to
    int new_face(int label);
    void link(int h, int hnext) {
        hnext_[h] = hnext;
        hprev_[hnext] = h;
    }
    //! Makes a, b, c the halfedge loop of face f, starting at a.
    void make_triangle(int f, int a, int b, int c);
    void adjust_outgoing_halfedge(int v);
    PropertyContainer& properties(Element kind) {
        return const_cast<PropertyContainer&>(static_cast<const SurfaceMesh*>(this)->properties(kind));
    }
    const PropertyContainer& properties(Element kind) const {
        switch (kind) {
            case Element::Vertex:
                return vprops_;
            case Element::Halfedge:
                return hprops_;
            case Element::Edge:
                return eprops_;
            default:
                return fprops_;
        }
    }
    void remove_edge_helper(int h);
    void remove_loop_helper(int h);

    std::vector<Vec3> vpoint_;
    std::vector<int> vhalfedge_;
    std::vector<uint8_t> vlocked_, vdeleted_;
    std::vector<int> hvertex_, hnext_, hprev_, hface_;
    std::vector<uint8_t> efeature_, edeleted_;
    std::vector<int> fhalfedge_, flabel_;
    std::vector<uint8_t> fdeleted_;
    int deleted_vertices_ = 0, deleted_edges_ = 0, deleted_faces_ = 0;
    PropertyContainer vprops_, hprops_, eprops_, fprops_;
};

//! Whether interior edge e of \p mesh lies between faces of different labels (false on borders).
bool is_label_boundary(const SurfaceMesh& mesh, int e);

//! Per vertex of \p mesh, a representative vertex of its connected component (vertices joined
//! through faces; an isolated or deleted vertex is its own).
std::vector<int> connected_components(const SurfaceMesh& mesh);

}  // namespace lwr
