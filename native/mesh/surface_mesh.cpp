#include "mesh/surface_mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace lwr {

namespace {

std::string describe(const char* what, int index) {
    std::ostringstream s;
    s << what << ' ' << index;
    return s.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Construction and export

SurfaceMesh SurfaceMesh::from_arrays(const Points& V, const Faces& F) {
    SurfaceMesh m;
    const int nv = static_cast<int>(V.rows());
    const int nf = static_cast<int>(F.rows());
    m.vpoint_.reserve(nv);
    for (int v = 0; v < nv; ++v) m.new_vertex(V.row(v).transpose());
    for (int f = 0; f < nf; ++f) {
        for (int i = 0; i < 3; ++i) {
            if (F(f, i) < 0 || F(f, i) >= nv) {
                std::ostringstream s;
                s << "face " << f << ": vertex index " << F(f, i) << " out of range (" << nv << " vertices)";
                throw std::invalid_argument(s.str());
            }
        }
        if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
            throw std::invalid_argument(describe("degenerate face", f) + ": repeats a vertex");
    }

    // Match face corners into edges by sorting them on their undirected edge: a run of one is a
    // border edge, a run of two must be two opposite directions. Sorting beats hashing here.
    struct Corner {
        uint64_t key;  // (min vertex, max vertex)
        int corner;    // 3 f + i: the directed edge F(f, i) -> F(f, i + 1)
    };
    std::vector<Corner> corners(3 * static_cast<size_t>(nf));
    for (int f = 0; f < nf; ++f)
        for (int i = 0; i < 3; ++i) {
            const auto [lo, hi] = std::minmax(F(f, i), F(f, (i + 1) % 3));
            corners[3 * f + i] = {(static_cast<uint64_t>(lo) << 32) | static_cast<uint32_t>(hi), 3 * f + i};
        }
    std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
        return a.key < b.key || (a.key == b.key && a.corner < b.corner);
    });
    auto from_of = [&](int c) { return F(c / 3, c % 3); };
    auto to_of = [&](int c) { return F(c / 3, (c % 3 + 1) % 3); };

    // Validate the runs and pair each corner with its opposite (-1 on a border).
    std::vector<int> partner(corners.size(), kInvalid);
    for (size_t i = 0; i < corners.size();) {
        size_t j = i + 1;
        while (j < corners.size() && corners[j].key == corners[i].key) ++j;
        const int c0 = corners[i].corner;
        const int a = from_of(c0), b = to_of(c0);
        if (j - i > 2) {
            std::ostringstream s;
            s << "edge (" << a << ", " << b << ") is shared by " << (j - i) << " faces (" << c0 / 3 << ", "
              << corners[i + 1].corner / 3 << ", " << corners[i + 2].corner / 3 << (j - i > 3 ? ", ..." : "")
              << "): non-manifold edge or duplicate face";
            throw std::invalid_argument(s.str());
        }
        if (j - i == 2) {
            const int c1 = corners[i + 1].corner;
            if (from_of(c1) == a) {
                std::ostringstream s;
                s << "face " << c1 / 3 << ": edge (" << a << ", " << b << ") is already used in "
                  << "the same direction by face " << c0 / 3 << " (non-manifold edge or inconsistent orientation)";
                throw std::invalid_argument(s.str());
            }
            // Two faces on the same three vertices (a face and its reverse) close a two-face
            // pillow that no operation can keep valid.
            if (F(c0 / 3, (c0 % 3 + 2) % 3) == F(c1 / 3, (c1 % 3 + 2) % 3)) {
                std::ostringstream s;
                s << "face " << c1 / 3 << " duplicates face " << c0 / 3 << " (same three vertices, duplicate face)";
                throw std::invalid_argument(s.str());
            }
            partner[c0] = c1;
            partner[c1] = c0;
        }
        i = j;
    }
    // Edges in the order their first corner appears, so edge numbering follows the faces.
    std::vector<int> corner_halfedge(corners.size(), kInvalid);
    m.hvertex_.reserve(2 * corners.size());
    for (int c = 0; c < static_cast<int>(corners.size()); ++c) {
        if (corner_halfedge[c] != kInvalid) continue;
        corner_halfedge[c] = m.new_edge(from_of(c), to_of(c));
        if (partner[c] != kInvalid) corner_halfedge[partner[c]] = opposite(corner_halfedge[c]);
    }
    m.fhalfedge_.reserve(nf);
    for (int f = 0; f < nf; ++f) {
        const int fi = m.new_face(0);
        const int* h = &corner_halfedge[3 * f];
        m.fhalfedge_[fi] = h[0];
        for (int i = 0; i < 3; ++i) {
            m.hface_[h[i]] = fi;
            m.link(h[i], h[(i + 1) % 3]);
        }
    }

    // Link border halfedges: the one ending at b continues with the border halfedge leaving b.
    std::vector<int> border_out(nv, kInvalid);
    for (int h = 0; h < m.halfedges_size(); ++h) {
        if (m.hface_[h] != kInvalid) continue;
        const int v = m.from_vertex(h);
        if (border_out[v] != kInvalid)
            throw std::invalid_argument(describe("non-manifold vertex", v) + ": more than one border fan meets there");
        border_out[v] = h;
    }
    for (int h = 0; h < m.halfedges_size(); ++h)
        if (m.hface_[h] == kInvalid) m.link(h, border_out[m.to_vertex(h)]);

    // Outgoing halfedges; a vertex whose fan does not cover all its edges is non-manifold.
    std::vector<int> out_count(nv, 0);
    for (int h = 0; h < m.halfedges_size(); ++h) {
        ++out_count[m.from_vertex(h)];
        if (m.vhalfedge_[m.from_vertex(h)] == kInvalid) m.vhalfedge_[m.from_vertex(h)] = h;
    }
    for (int v = 0; v < nv; ++v) {
        if (m.vhalfedge_[v] == kInvalid) continue;
        if (border_out[v] != kInvalid) m.vhalfedge_[v] = border_out[v];
        int n = 0;
        m.for_each_outgoing(v, [&](int) { ++n; });
        if (n != out_count[v])
            throw std::invalid_argument(describe("non-manifold vertex", v) + ": several fans of faces meet there");
    }
    return m;
}

Points SurfaceMesh::points() const {
    Points V(n_vertices(), 3);
    int i = 0;
    for (int v = 0; v < vertices_size(); ++v)
        if (!vdeleted_[v]) V.row(i++) = vpoint_[v].transpose();
    return V;
}

Faces SurfaceMesh::faces() const {
    std::vector<int> index(vertices_size(), kInvalid);
    int n = 0;
    for (int v = 0; v < vertices_size(); ++v)
        if (!vdeleted_[v]) index[v] = n++;
    Faces F(n_faces(), 3);
    int i = 0;
    for (int f = 0; f < faces_size(); ++f) {
        if (fdeleted_[f]) continue;
        const auto c = face_vertices(f);
        F.row(i++) << index[c[0]], index[c[1]], index[c[2]];
    }
    return F;
}

Labels SurfaceMesh::labels() const {
    Labels L(n_faces());
    int i = 0;
    for (int f = 0; f < faces_size(); ++f)
        if (!fdeleted_[f]) L[i++] = flabel_[f];
    return L;
}

void SurfaceMesh::set_labels(const Labels& labels) {
    if (labels.size() != n_faces())
        throw std::invalid_argument("labels: " + std::to_string(labels.size()) + " values for " +
                                    std::to_string(n_faces()) + " faces");
    int i = 0;
    for (int f = 0; f < faces_size(); ++f)
        if (!fdeleted_[f]) flabel_[f] = labels[i++];
}

// ---------------------------------------------------------------------------------------------
// Queries

int SurfaceMesh::valence(int v) const {
    int n = 0;
    for_each_outgoing(v, [&](int) { ++n; });
    return n;
}

int SurfaceMesh::find_halfedge(int v0, int v1) const {
    int found = kInvalid;
    const int h0 = vhalfedge_[v0];
    if (h0 == kInvalid) return found;
    int h = h0;
    do {
        if (hvertex_[h] == v1) return h;
        h = rotate_cw(h);
    } while (h != h0);
    return found;
}

std::array<int, 3> SurfaceMesh::face_vertices(int f) const {
    const int h = fhalfedge_[f];
    return {hvertex_[prev(h)], hvertex_[h], hvertex_[next(h)]};
}

Vec3 SurfaceMesh::face_normal(int f) const {
    const auto c = face_vertices(f);
    const Vec3 n = (vpoint_[c[1]] - vpoint_[c[0]]).cross(vpoint_[c[2]] - vpoint_[c[0]]);
    const double len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double SurfaceMesh::face_area(int f) const {
    const auto c = face_vertices(f);
    return 0.5 * (vpoint_[c[1]] - vpoint_[c[0]]).cross(vpoint_[c[2]] - vpoint_[c[0]]).norm();
}

Vec3 SurfaceMesh::vertex_normal(int v) const {
    Vec3 n = Vec3::Zero();
    for_each_outgoing(v, [&](int h) {
        if (is_border_halfedge(h)) return;
        const Vec3& p = vpoint_[v];
        const Vec3 a = vpoint_[hvertex_[h]] - p;
        const Vec3 b = vpoint_[hvertex_[next(h)]] - p;
        const double la = a.norm(), lb = b.norm();
        if (la == 0 || lb == 0) return;
        const double angle = std::acos(std::clamp(a.dot(b) / (la * lb), -1.0, 1.0));
        n += angle * face_normal(face(h));
    });
    const double len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

// ---------------------------------------------------------------------------------------------
// Element creation

int SurfaceMesh::new_vertex(const Vec3& p) {
    vpoint_.push_back(p);
    vhalfedge_.push_back(kInvalid);
    vlocked_.push_back(0);
    vdeleted_.push_back(0);
    vprops_.push_back();
    return vertices_size() - 1;
}

int SurfaceMesh::new_edge(int from, int to) {
    const int h = halfedges_size();
    hvertex_.push_back(to);
    hvertex_.push_back(from);
    hnext_.push_back(kInvalid);
    hnext_.push_back(kInvalid);
    hprev_.push_back(kInvalid);
    hprev_.push_back(kInvalid);
    hface_.push_back(kInvalid);
    hface_.push_back(kInvalid);
    efeature_.push_back(0);
    edeleted_.push_back(0);
    hprops_.push_back();
    hprops_.push_back();
    eprops_.push_back();
    return h;
}

int SurfaceMesh::new_face(int label) {
    fhalfedge_.push_back(kInvalid);
    flabel_.push_back(label);
    fdeleted_.push_back(0);
    fprops_.push_back();
    return faces_size() - 1;
}

void SurfaceMesh::make_triangle(int f, int a, int b, int c) {
    fhalfedge_[f] = a;
    hface_[a] = hface_[b] = hface_[c] = f;
    link(a, b);
    link(b, c);
    link(c, a);
}

void SurfaceMesh::adjust_outgoing_halfedge(int v) {
    const int h0 = vhalfedge_[v];
    if (h0 == kInvalid) return;
    int h = h0;
    do {
        if (is_border_halfedge(h)) {
            vhalfedge_[v] = h;
            return;
        }
        h = rotate_cw(h);
    } while (h != h0);
}

// ---------------------------------------------------------------------------------------------
// Flip

bool SurfaceMesh::is_flip_ok(int e) const {
    if (is_border_edge(e)) return false;
    const int h0 = halfedge_of_edge(e, 0), h1 = halfedge_of_edge(e, 1);
    const int v0 = hvertex_[next(h0)], v1 = hvertex_[next(h1)];
    if (v0 == v1) return false;
    return find_halfedge(v0, v1) == kInvalid;
}

void SurfaceMesh::flip(int e) {
    const int a0 = halfedge_of_edge(e, 0), b0 = halfedge_of_edge(e, 1);
    const int a1 = next(a0), a2 = next(a1);
    const int b1 = next(b0), b2 = next(b1);
    const int va0 = hvertex_[a0], va1 = hvertex_[a1];
    const int vb0 = hvertex_[b0], vb1 = hvertex_[b1];
    const int fa = hface_[a0], fb = hface_[b0];

    hvertex_[a0] = va1;
    hvertex_[b0] = vb1;
    link(a0, a2);
    link(a2, b1);
    link(b1, a0);
    link(b0, b2);
    link(b2, a1);
    link(a1, b0);
    hface_[a1] = fb;
    hface_[b1] = fa;
    fhalfedge_[fa] = a0;
    fhalfedge_[fb] = b0;
    if (vhalfedge_[va0] == b0) vhalfedge_[va0] = a1;
    if (vhalfedge_[vb0] == a0) vhalfedge_[vb0] = b1;
}

// ---------------------------------------------------------------------------------------------
// Split

int SurfaceMesh::split(int e, const Vec3& p) {
    const int v = new_vertex(p);
    const int h0 = halfedge_of_edge(e, 0), o0 = halfedge_of_edge(e, 1);
    const int v2 = hvertex_[o0];
    const int e1 = new_edge(v, v2), t1 = opposite(e1);
    efeature_[edge(e1)] = efeature_[e];
    const int f0 = hface_[h0], f3 = hface_[o0];

    vhalfedge_[v] = h0;
    hvertex_[o0] = v;

    if (f0 != kInvalid) {
        const int h1 = next(h0), h2 = next(h1);
        const int e0 = new_edge(v, hvertex_[h1]);
        const int f1 = new_face(flabel_[f0]);
        make_triangle(f0, h0, h1, opposite(e0));
        make_triangle(f1, h2, t1, e0);
    } else {
        link(prev(h0), t1);
        link(t1, h0);
    }

    if (f3 != kInvalid) {
        const int o1 = next(o0), o2 = next(o1);
        const int e2 = new_edge(v, hvertex_[o1]);
        const int f2 = new_face(flabel_[f3]);
        make_triangle(f2, o1, opposite(e2), e1);
        make_triangle(f3, o0, e2, o2);
    } else {
        link(e1, next(o0));
        link(o0, e1);
        vhalfedge_[v] = e1;
    }

    if (vhalfedge_[v2] == h0) vhalfedge_[v2] = t1;
    return v;
}

// ---------------------------------------------------------------------------------------------
// Collapse

bool SurfaceMesh::is_collapse_ok(int v0v1) const {
    const int v1v0 = opposite(v0v1);
    const int v0 = hvertex_[v1v0], v1 = hvertex_[v0v1];
    int vl = kInvalid, vr = kInvalid;

    // The two other edges of a face next to the edge must not both be border edges.
    if (!is_border_halfedge(v0v1)) {
        vl = hvertex_[next(v0v1)];
        const int h1 = next(v0v1), h2 = next(h1);
        if (is_border_halfedge(opposite(h1)) && is_border_halfedge(opposite(h2))) return false;
    }
    if (!is_border_halfedge(v1v0)) {
        vr = hvertex_[next(v1v0)];
        const int h1 = next(v1v0), h2 = next(h1);
        if (is_border_halfedge(opposite(h1)) && is_border_halfedge(opposite(h2))) return false;
    }
    if (vl == vr) return false;

    // An interior edge between two border vertices would pinch the surface.
    if (is_border_vertex(v0) && is_border_vertex(v1) && !is_border_halfedge(v0v1) && !is_border_halfedge(v1v0))
        return false;

    // The one-rings may share only vl and vr.
    bool ok = true;
    for_each_outgoing(v0, [&](int h) {
        const int w = hvertex_[h];
        if (w != v1 && w != vl && w != vr && find_halfedge(w, v1) != kInvalid) ok = false;
    });
    if (!ok) return false;

    // A closed mesh must not shrink below a tetrahedron.
    if (!is_border_vertex(v0) && !is_border_vertex(v1) && valence(v0) == 3 && valence(v1) == 3) return false;
    return true;
}

bool SurfaceMesh::collapse_folds_over(int h, double max_normal_angle_deg) const {
    const int v0 = from_vertex(h), v1 = to_vertex(h);
    const Vec3& target = vpoint_[v1];
    const double cos_limit = std::cos(max_normal_angle_deg * M_PI / 180.0);
    bool folds = false;
    for_each_outgoing(v0, [&](int g) {
        if (folds || is_border_halfedge(g)) return;
        const int a = hvertex_[g], b = hvertex_[next(g)];
        if (a == v1 || b == v1) return;  // this face disappears
        const Vec3& pa = vpoint_[a];
        const Vec3& pb = vpoint_[b];
        const Vec3 n_old = (pa - vpoint_[v0]).cross(pb - vpoint_[v0]);
        const Vec3 n_new = (pa - target).cross(pb - target);
        const double lo = n_old.norm(), ln = n_new.norm();
        if (ln <= 1e-14 * (pa - pb).squaredNorm())
            folds = true;  // degenerate after
        else if (lo > 0 && n_old.dot(n_new) < cos_limit * lo * ln)
            folds = true;
    });
    return folds;
}

void SurfaceMesh::collapse(int h) {
    const int h0 = h;
    const int h1 = prev(h0);
    const int o0 = opposite(h0);
    const int o1 = next(o0);
    remove_edge_helper(h0);
    if (next(next(h1)) == h1) remove_loop_helper(h1);
    if (next(next(o1)) == o1) remove_loop_helper(o1);
}

void SurfaceMesh::remove_edge_helper(int h) {
    const int hn = next(h), hp = prev(h);
    const int o = opposite(h);
    const int on = next(o), op = prev(o);
    const int fh = hface_[h], fo = hface_[o];
    const int vh = hvertex_[h], vo = hvertex_[o];

    // Every halfedge ending at vo now ends at vh.
    for_each_outgoing(vo, [&](int hc) { hvertex_[opposite(hc)] = vh; });
    link(hp, hn);
    link(op, on);
    if (fh != kInvalid) fhalfedge_[fh] = hn;
    if (fo != kInvalid) fhalfedge_[fo] = on;
    if (vhalfedge_[vh] == o) vhalfedge_[vh] = hn;
    adjust_outgoing_halfedge(vh);
    vhalfedge_[vo] = kInvalid;

    vdeleted_[vo] = 1;
    ++deleted_vertices_;
    edeleted_[edge(h)] = 1;
    ++deleted_edges_;
}

void SurfaceMesh::remove_loop_helper(int h) {
    const int h0 = h, h1 = next(h0);
    const int o0 = opposite(h0), o1 = opposite(h1);
    const int v0 = hvertex_[h0], v1 = hvertex_[h1];
    const int fh = hface_[h0], fo = hface_[o0];

    // The edge that survives keeps the constraint of the one merged into it.
    efeature_[edge(h1)] = efeature_[edge(h1)] | efeature_[edge(h0)];
    link(h1, next(o0));
    link(prev(o0), h1);
    hface_[h1] = fo;
    vhalfedge_[v0] = h1;
    adjust_outgoing_halfedge(v0);
    vhalfedge_[v1] = o1;
    adjust_outgoing_halfedge(v1);
    if (fo != kInvalid && fhalfedge_[fo] == o0) fhalfedge_[fo] = h1;

    if (fh != kInvalid) {
        fdeleted_[fh] = 1;
        ++deleted_faces_;
    }
    edeleted_[edge(h)] = 1;
    ++deleted_edges_;
}

// ---------------------------------------------------------------------------------------------
// Garbage collection

int SurfaceMesh::delete_isolated_vertices() {
    int n = 0;
    for (int v = 0; v < vertices_size(); ++v)
        if (!vdeleted_[v] && is_isolated(v)) {
            vdeleted_[v] = true;
            ++n;
        }
    deleted_vertices_ += n;
    return n;
}

void SurfaceMesh::garbage_collection() {
    if (!has_garbage()) return;
    std::vector<int> vmap(vertices_size(), kInvalid), hmap(halfedges_size(), kInvalid), emap(edges_size(), kInvalid),
        fmap(faces_size(), kInvalid);
    int nv = 0, ne = 0, nf = 0;
    for (int v = 0; v < vertices_size(); ++v)
        if (!vdeleted_[v]) vmap[v] = nv++;
    for (int e = 0; e < edges_size(); ++e)
        if (!edeleted_[e]) {
            hmap[2 * e] = 2 * ne;
            hmap[2 * e + 1] = 2 * ne + 1;
            emap[e] = ne++;
        }
    for (int f = 0; f < faces_size(); ++f)
        if (!fdeleted_[f]) fmap[f] = nf++;
    auto remap = [](int i, const std::vector<int>& map) { return i == kInvalid ? i : map[i]; };

    for (int v = 0; v < vertices_size(); ++v) {
        const int t = vmap[v];
        if (t == kInvalid) continue;
        vpoint_[t] = vpoint_[v];
        vhalfedge_[t] = remap(vhalfedge_[v], hmap);
        vlocked_[t] = vlocked_[v];
    }
    for (int h = 0; h < halfedges_size(); ++h) {
        const int t = hmap[h];
        if (t == kInvalid) continue;
        hvertex_[t] = vmap[hvertex_[h]];
        hnext_[t] = hmap[hnext_[h]];
        hprev_[t] = hmap[hprev_[h]];
        hface_[t] = remap(hface_[h], fmap);
    }
    for (int e = 0; e < edges_size(); ++e)
        if (!edeleted_[e]) efeature_[emap[e]] = efeature_[e];
    for (int f = 0; f < faces_size(); ++f) {
        const int t = fmap[f];
        if (t == kInvalid) continue;
        fhalfedge_[t] = hmap[fhalfedge_[f]];
        flabel_[t] = flabel_[f];
    }

    vpoint_.resize(nv);
    vhalfedge_.resize(nv);
    vlocked_.resize(nv);
    vdeleted_.assign(nv, 0);
    for (auto* a : {&hvertex_, &hnext_, &hprev_, &hface_}) a->resize(2 * ne);
    efeature_.resize(ne);
    edeleted_.assign(ne, 0);
    fhalfedge_.resize(nf);
    flabel_.resize(nf);
    fdeleted_.assign(nf, 0);
    deleted_vertices_ = deleted_edges_ = deleted_faces_ = 0;
    vprops_.compact(vmap, nv);
    hprops_.compact(hmap, 2 * ne);
    eprops_.compact(emap, ne);
    fprops_.compact(fmap, nf);
}

// ---------------------------------------------------------------------------------------------
// Invariants

std::string SurfaceMesh::check_invariants(bool require_labels) const {
    std::ostringstream err;
    auto valid_h = [&](int h) { return h >= 0 && h < halfedges_size() && !edeleted_[edge(h)]; };

    for (int h = 0; h < halfedges_size(); ++h) {
        if (edeleted_[edge(h)]) continue;
        const int v = hvertex_[h];
        if (v < 0 || v >= vertices_size() || vdeleted_[v]) {
            err << "halfedge " << h << " points to missing vertex " << v;
            return err.str();
        }
        if (!valid_h(hnext_[h]) || !valid_h(hprev_[h])) {
            err << "halfedge " << h << " links to a missing halfedge";
            return err.str();
        }
        if (hprev_[hnext_[h]] != h || hnext_[hprev_[h]] != h) {
            err << "halfedge " << h << ": next/prev links disagree";
            return err.str();
        }
        if (hvertex_[opposite(h)] == v) {
            err << "edge " << edge(h) << " is a loop at vertex " << v;
            return err.str();
        }
        if (from_vertex(hnext_[h]) != v) {
            err << "halfedge " << h << ": next does not start where it ends";
            return err.str();
        }
        const int f = hface_[h];
        if (f != kInvalid && (f < 0 || f >= faces_size() || fdeleted_[f])) {
            err << "halfedge " << h << " belongs to missing face " << f;
            return err.str();
        }
        if (hface_[hnext_[h]] != f) {
            err << "halfedge " << h << ": its face loop mixes faces";
            return err.str();
        }
        if (f == kInvalid && hface_[opposite(h)] == kInvalid) {
            err << "edge " << edge(h) << " has no face on either side";
            return err.str();
        }
        if (f == kInvalid && next(next(h)) == h) {
            err << "border loop of two edges at halfedge " << h;
            return err.str();
        }
    }
    for (int f = 0; f < faces_size(); ++f) {
        if (fdeleted_[f]) continue;
        const int h = fhalfedge_[f];
        if (!valid_h(h) || hface_[h] != f) {
            err << "face " << f << " has a broken halfedge";
            return err.str();
        }
        if (next(next(next(h))) != h) {
            err << "face " << f << " is not a triangle";
            return err.str();
        }
        if (require_labels && flabel_[f] < 0) {
            err << "face " << f << " has no label";
            return err.str();
        }
    }
    std::vector<int> out_count(vertices_size(), 0);
    for (int h = 0; h < halfedges_size(); ++h)
        if (!edeleted_[edge(h)]) ++out_count[from_vertex(h)];
    std::vector<int> ring;
    for (int v = 0; v < vertices_size(); ++v) {
        if (vdeleted_[v]) continue;
        if (!vpoint_[v].allFinite()) {
            err << "vertex " << v << " has a non-finite position";
            return err.str();
        }
        const int h0 = vhalfedge_[v];
        if (h0 == kInvalid) {
            if (out_count[v] != 0) {
                err << "vertex " << v << " has edges but no outgoing halfedge";
                return err.str();
            }
            continue;
        }
        if (!valid_h(h0) || from_vertex(h0) != v) {
            err << "vertex " << v << " has a broken outgoing halfedge";
            return err.str();
        }
        int n = 0, borders = 0;
        ring.clear();
        int h = h0;
        do {
            ++n;
            if (is_border_halfedge(h)) ++borders;
            ring.push_back(hvertex_[h]);
            h = rotate_cw(h);
        } while (h != h0 && n <= out_count[v]);
        if (n != out_count[v]) {
            err << "vertex " << v << " is non-manifold (its fan covers " << n << " of " << out_count[v] << " edges)";
            return err.str();
        }
        if (borders > 1) {
            err << "vertex " << v << " is non-manifold (" << borders << " border gaps)";
            return err.str();
        }
        if (borders == 1 && !is_border_halfedge(h0)) {
            err << "border vertex " << v << " does not start at its border halfedge";
            return err.str();
        }
        std::sort(ring.begin(), ring.end());
        if (std::adjacent_find(ring.begin(), ring.end()) != ring.end()) {
            err << "vertex " << v << " has two edges to the same neighbour";
            return err.str();
        }
    }
    return {};
}

bool is_label_boundary(const SurfaceMesh& mesh, int e) {
    if (mesh.is_border_edge(e)) return false;
    const int h = SurfaceMesh::halfedge_of_edge(e, 0);
    return mesh.label(mesh.face(h)) != mesh.label(mesh.face(SurfaceMesh::opposite(h)));
}

std::vector<int> connected_components(const SurfaceMesh& mesh) {
    std::vector<int> parent(mesh.vertices_size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (int f = 0; f < mesh.faces_size(); ++f) {
        if (mesh.is_deleted_face(f)) continue;
        const auto fv = mesh.face_vertices(f);
        for (int i = 1; i < 3; ++i) parent[find(fv[i])] = find(fv[0]);
    }
    for (int v = 0; v < mesh.vertices_size(); ++v) parent[v] = find(v);
    return parent;
}

}  // namespace lwr
