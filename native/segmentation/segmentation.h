// Segmentation of a mesh along traced curves: the curves become chains of constrained mesh edges
// and every face gets the label of the region it lies in.
//
// Two methods. `Refine` is the paper's refinement (Khan et al. 2018, Sec. 3.2): vertices near the
// curve are translated onto it (never the control vertices, which stay where they were picked), crossed edges are
// flipped or (every second one) split with the new vertex on the curve, small angles near the new boundary are
// collapsed or flipped away, and the boundary is smoothed along the curve; the mesh barely changes. Where cutting
// through would make triangles below min_angle_deg (the curve runs through input slivers, or back along itself), the
// chain follows existing edges within 0.3 mean edges of the curve instead, leaving the input's
// triangles as they are; so does an operation whose triangles would leave the input surface by
// more than a small share of the error bound. `Cut` is the Live-wire baseline of
// the paper's Table 1: every curve point becomes a vertex and the crossed faces are split, slivers
// and all.
#pragma once

#include "livewire/curve.h"
#include "mesh/progress.h"
#include "mesh/surface_mesh.h"
#include "mesh/types.h"

#include <vector>

namespace lwr {

struct SegmentOptions {
    enum class Method { Refine, Cut };
    Method method = Method::Refine;
    bool smooth = true;          //!< Refine: slide boundary vertices along the curve afterwards
    double snap_fraction = 0.4;  //!< Refine: translate a vertex only if closer than this share
                                 //!< of the shortest edge around it
    double min_angle_deg = 20;   //!< Refine: no operation may create a smaller angle near the curve
    int max_rounds = 50;         //!< bound of the clean-up and smoothing iterations
    //! Refine: the error bound of the pipeline (0: kDefaultMaxErrorFraction of the bounding-box
    //! diagonal; infinity: none). No triangle refine makes strays farther than
    //! kRefineErrorShare of it from the input surface.
    double max_error = 0;
    Progress progress;  //!< called at every step (a few per curve point); false -> Cancelled
};

//! Share of the error bound that refine may use: the remeshing after it needs the rest.
constexpr double kRefineErrorShare = 0.5;

struct SegmentResult {
    SurfaceMesh mesh;        //!< garbage-collected; every face labeled; curve edges are features
    int segments = 0;        //!< number of labels, 0..segments-1
    int added_vertices = 0;  //!< vertices inserted (minus vertices removed by collapses)
    int moved_vertices = 0;  //!< input vertices translated onto a curve
    int unlabeled_left = 0;  //!< faces without a label (always 0: flood fill labels every face)
    //! Links between consecutive curve vertices that could not be joined by mesh edges (0 when the
    //! curves were embedded completely; otherwise the labels may merge regions across the gap).
    int gaps = 0;
    //! Triangles touching a curve with an angle below min_angle_deg that were not in the input
    //! (Refine keeps this at 0 when it can; Cut does not try).
    int small_angle_faces = 0;
    //! Per face of `mesh`: the input triangle (row of F) it is, with the same three vertices at
    //! the same positions, or -1 for a face the segmentation made or changed. What lets a caller
    //! keep the data of the faces the curves do not touch (polygons, UVs) exactly.
    std::vector<int> face_source;
    //! Per vertex of `mesh`: the input vertex (row of V) it is (moved onto a curve, perhaps), or
    //! -1 for a vertex the segmentation inserted.
    std::vector<int> vertex_source;
};

//! Embeds `curves` (traced on the mesh V, F: their vertex and edge indices refer to these arrays)
//! as chains of constrained edges and labels the faces by flood fill over non-constrained edges.
//! An open curve that separates nothing is still embedded (it lies inside one segment); curves that
//! cross get a common vertex at the crossing. No curves: the mesh is returned unchanged with one
//! segment (all labels 0).
//! \throw std::invalid_argument for a bad mesh (see SurfaceMesh::from_arrays), a curve point whose
//!        vertex or edge does not exist, t outside (0, 1), consecutive points on no common face,
//!        a closed curve with fewer than 3 points or an open one with fewer than 2
//! \throw Cancelled when options.progress returned false (the inputs are not changed)
SegmentResult segment(const Points& V, const Faces& F, const std::vector<Curve>& curves,
                      const SegmentOptions& options = {});

}  // namespace lwr
