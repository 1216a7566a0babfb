// Tangential smoothing of the remesher (Remesher, remesher.h): vertices move towards the weighted
// centroid of their faces in their tangent plane (along their line when they slide), damped on
// tips and ridges, then are projected back onto the input.
#include "mesh/parallel.h"
#include "remeshing/remesher.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lwr {

namespace {

constexpr int kSmoothingSteps = 5;  // tangential smoothing steps per iteration
// Smoothing slows down where face normals deviate from the vertex normal (cosines below
// kSmoothCos), and leaves a vertex in place below kSharpCos (a tip or a ridge).
constexpr double kSharpCos = 0.3, kSmoothCos = 0.8;
// An edge is a ridge where its faces' normals differ by more than a symmetric ridge whose faces
// start the damping (cosine 2 kSmoothCos^2 - 1, about 74 degrees).
constexpr double kRidgeCos = 2 * kSmoothCos * kSmoothCos - 1;
// A vertex slides along its ridge only where the ridge turns by less than 45 degrees.
constexpr double kStraightRidgeCos = 0.7071;

//! Frees a vector's memory (clear() keeps it).
template <class T>
void release(std::vector<T>& v) {
    std::vector<T>().swap(v);
}

}  // namespace

// Also classifies every vertex into `freedom` (Fixed for deleted ones). Only free vertices get
// ring slots: the others do not use their corner angles.
void Remesher::flatten_rings(std::vector<Freedom>& freedom) {
    const int n = m_.vertices_size();
    freedom.assign(n, Freedom::Fixed);
    std::vector<int> slot_of(m_.halfedges_size(), -1);
    ring_begin_.resize(n + 1);
    ring_face_.clear();
    for (int v = 0; v < n; ++v) {
        ring_begin_[v] = static_cast<int>(ring_face_.size());
        if (m_.is_deleted_vertex(v)) continue;
        int constrained = 0;
        m_.for_each_outgoing(v, [&](int h) { constrained += m_.is_feature(SurfaceMesh::edge(h)); });
        freedom[v] = freedom_of(m_, v, constrained);
        if (freedom[v] != Freedom::Free) continue;
        m_.for_each_outgoing(v, [&](int h) {
            if (m_.is_border_halfedge(h)) return;
            slot_of[h] = static_cast<int>(ring_face_.size());
            ring_face_.push_back(m_.face(h));
        });
    }
    ring_begin_[n] = static_cast<int>(ring_face_.size());
    ring_angle_.resize(ring_face_.size());
    corners_.resize(m_.faces_size());
    for (int f = 0; f < m_.faces_size(); ++f) {
        FaceCorners& c = corners_[f];
        c.v[0] = -1;
        if (m_.is_deleted_face(f)) continue;
        // Corner k is from_vertex(h[k]) = to_vertex(h[k + 2]).
        const int h[3] = {m_.halfedge_of_face(f), m_.next(h[0]), m_.next(h[1])};
        for (int k = 0; k < 3; ++k) {
            c.v[k] = m_.to_vertex(h[(k + 2) % 3]);
            c.slot[k] = slot_of[h[k]];
        }
        c.size = (size_[c.v[0]] + size_[c.v[1]] + size_[c.v[2]]) / 3.0;
    }
}

// One pass over the faces computes what a smoothing step of their corners needs.
void Remesher::cache_faces() {
    faces_.resize(m_.faces_size());
    parallel_for(m_.faces_size(), [&](int f) {
        const FaceCorners& fc = corners_[f];
        if (fc.v[0] < 0) return;
        const Vec3* p[3] = {&m_.position(fc.v[0]), &m_.position(fc.v[1]), &m_.position(fc.v[2])};
        const Vec3 cross = (*p[1] - *p[0]).cross(*p[2] - *p[0]);
        FaceCache& c = faces_[f];
        c.area2 = cross.norm();
        c.normal = c.area2 > 0 ? Vec3(cross / c.area2) : Vec3::Zero();
        c.centroid = (*p[0] + *p[1] + *p[2]) / 3.0;
        c.weight = std::max(0.5 * c.area2, 1e-300) / (fc.size * fc.size);
        // Edge k runs from corner k to corner k + 1; corner k lies between edges k and k + 2.
        const Vec3 e[3] = {*p[1] - *p[0], *p[2] - *p[1], *p[0] - *p[2]};
        const double len[3] = {e[0].norm(), e[1].norm(), e[2].norm()};
        for (int k = 0; k < 3; ++k) {
            const int j = (k + 2) % 3;
            if (fc.slot[k] < 0) continue;  // not a free vertex
            ring_angle_[fc.slot[k]] =
                len[k] > 0 && len[j] > 0 ? std::acos(std::clamp(-e[k].dot(e[j]) / (len[k] * len[j]), -1.0, 1.0)) : 0.0;
        }
    });
}

// Displacement of v along the line through its two neighbours across the outgoing halfedges h
// with on_line(h), towards their (size-weighted) mean.
template <class OnLine>
Vec3 Remesher::line_step(int v, OnLine on_line) const {
    const Vec3& p = m_.position(v);
    Vec3 mean = Vec3::Zero(), tangent = Vec3::Zero();
    double weight = 0;
    int count = 0;
    m_.for_each_outgoing(v, [&](int h) {
        if (!on_line(h)) return;
        const int w = m_.to_vertex(h);
        const Vec3 d = m_.position(w) - p;
        const double len = d.norm(), wt = len / (0.5 * (size_[v] + size_[w]));
        mean += wt * (p + 0.5 * d);
        weight += wt;
        if (len > 0) tangent += (count++ == 0 ? 1.0 : -1.0) * d / len;
    });
    if (weight <= 0 || tangent.norm() == 0) return Vec3::Zero();
    tangent.normalize();
    return tangent * tangent.dot(mean / weight - p);
}

// Tangential displacement of v towards the (size- and area-weighted) centroid of its faces;
// on a constraint line, along the line towards the weighted mean of its two line neighbours.
Vec3 Remesher::smoothing_step(int v, Freedom freedom) const {
    if (freedom == Freedom::Slide) return line_step(v, [&](int h) { return m_.is_feature(SurfaceMesh::edge(h)); });
    const Vec3& p = m_.position(v);
    // Angle-weighted vertex normal (as SurfaceMesh::vertex_normal) and weighted centroid.
    Vec3 n = Vec3::Zero(), centroid = Vec3::Zero();
    double weight = 0;
    const int begin = ring_begin_[v], end = ring_begin_[v + 1];
    for (int k = begin; k < end; ++k) {
        const FaceCache& f = faces_[ring_face_[k]];
        n += ring_angle_[k] * f.normal;
        centroid += f.weight * f.centroid;
        weight += f.weight;
    }
    if (weight <= 0) return Vec3::Zero();
    const double n_len = n.norm();
    if (n_len > 0) n /= n_len;
    double min_cos = 1;
    for (int k = begin; k < end; ++k) {
        const FaceCache& f = faces_[ring_face_[k]];
        if (f.area2 > 0) min_cos = std::min(min_cos, f.normal.dot(n));
    }
    const Vec3 u = centroid / weight - p;
    const Vec3 tangential = u - n * n.dot(u);
    if (min_cos >= kSmoothCos) return tangential;
    // A vertex on a tip or ridge moves less: sliding off it would cut the ridge. On a ridge (two
    // ridge edges) it slides along the ridge instead, which keeps the ridge and evens its edges.
    const double damping = std::clamp((min_cos - kSharpCos) / (kSmoothCos - kSharpCos), 0.0, 1.0);
    auto on_ridge = [&](int h) {
        const FaceCache &a = faces_[m_.face(h)], &b = faces_[m_.face(SurfaceMesh::opposite(h))];
        return a.area2 > 0 && b.area2 > 0 && a.normal.dot(b.normal) < kRidgeCos;
    };
    int ridges = 0;
    Vec3 d[2];
    m_.for_each_outgoing(v, [&](int h) {
        if (on_ridge(h) && ridges++ < 2) d[ridges - 1] = (m_.position(m_.to_vertex(h)) - p).normalized();
    });
    // A ridge that turns sharply is a tip: it stays.
    if (ridges == 2 && -d[0].dot(d[1]) > kStraightRidgeCos)
        return damping * tangential + (1 - damping) * line_step(v, on_ridge);
    return damping * tangential;
}

void Remesher::smooth_and_project() {
    const int n = m_.vertices_size();
    std::vector<Freedom> freedom;
    flatten_rings(freedom);
    std::vector<Vec3> update(n, Vec3::Zero()), start(n);
    for (int v = 0; v < n; ++v) start[v] = m_.position(v);
    for (int step = 0; step < kSmoothingSteps; ++step) {
        report_progress(opt_.progress, fraction_);
        cache_faces();
        parallel_for(n, [&](int v) {
            if (freedom[v] != Freedom::Fixed) update[v] = smoothing_step(v, freedom[v]);
        });
        for (int v = 0; v < n; ++v)
            if (freedom[v] != Freedom::Fixed) m_.set_position(v, m_.position(v) + update[v]);
    }
    // Each vertex was on the input before smoothing: it is within its displacement of it.
    parallel_for(n, [&](int v) { project(v, freedom[v], (m_.position(v) - start[v]).squaredNorm() * 1.01 + 1e-300); });
    // Rebuilt by the next smoothing: freed for the error measurement's tree and the next splits.
    release(faces_);
    release(corners_);
    release(ring_begin_);
    release(ring_face_);
    release(ring_angle_);
}
}  // namespace lwr
