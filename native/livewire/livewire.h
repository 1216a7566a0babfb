// Live-wire tracing (Zhuang et al. 2014): anisotropic geodesic curves through the user's control
// vertices, as shortest paths in a Steiner graph of the mesh (its vertices plus points inside
// every edge, joined across every face), so curves cross faces instead of zig-zagging on edges.
#pragma once

#include "curvature/curvature.h"
#include "livewire/curve.h"
#include "livewire/metric.h"
#include "mesh/surface_mesh.h"

#include <memory>
#include <optional>
#include <vector>

namespace lwr {

struct LiveWireOptions {
    //! Anisotropic: both metric variants ("max" and "min") are searched and each curve piece
    //! takes the cheaper one, so ridges and valleys are both followed. Isotropic: M = I.
    enum class Metric { Anisotropic, Isotropic } metric = Metric::Anisotropic;
    int steiner_points = 3;       //!< points inside every edge, in [0, 16]
    double alpha = 10;            //!< bound of the anisotropy, >= 1 (anisotropic_metric)
    int curvature_smoothing = 2;  //!< smoothing rounds of the curvature tensor (principal_curvatures)
};

//! Query object: built once per mesh, then traces any number of curves (which may touch or
//! cross each other). All methods are safe to call from several threads at once.
class LiveWire {
public:
    //! Builds the mesh, curvature, metric(s) and Steiner graph.
    //! \throw std::invalid_argument for a mesh SurfaceMesh::from_arrays rejects, non-finite
    //!        positions, no faces, or options out of range.
    LiveWire(const Points& V, const Faces& F, const LiveWireOptions& options = {});
    ~LiveWire();
    LiveWire(LiveWire&&) noexcept;
    LiveWire& operator=(LiveWire&&) noexcept;

    //! The curve through the control vertices in order; `closed` adds the piece last -> first.
    //! \throw std::invalid_argument for fewer than two control vertices, an index out of range or
    //!        on no face, two consecutive equal ones (for closed curves also last and first),
    //!        control vertices in different connected components, or a closed curve with fewer
    //!        than three distinct vertices.
    Curve trace(const std::vector<int>& control_vertices, bool closed = false) const;

    //! Propagates distances once from vertex v (both variants when anisotropic, in parallel).
    //! v is the seed from the start of the call; the propagation is readable while it runs:
    //! paths to the vertices nearest v are final first, and path_to() from another thread
    //! answers for them at once.
    //! \throw std::invalid_argument if v is out of range or on no face.
    void seed(int v);
    //! The curve from the seed to vertex w, by walking predecessors (no propagation); while
    //! seed() still runs and w's path is not final, waits until it is.
    //! control_points = {0, last}, or {0} when w is the seed.
    //! \throw std::invalid_argument if no seed is set, w is out of range, or w is not reachable.
    Curve path_to(int w) const;
    //! path_to(w) if w's path is final now, else nothing (waits for no propagation, only for
    //! the step of 1024 queue pops a running seed may be in).
    std::optional<Curve> path_to_if_final(int w) const;
    int seed_vertex() const;  //!< -1 before seed(); the seed being propagated during seed()

    const SurfaceMesh& mesh() const;
    const Curvature& curvature() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

//! Euclidean length of the curve's polyline (with the closing segment for a closed curve).
double curve_length(const Curve& curve);

}  // namespace lwr
