// Sharp edges and corners: where the surface has a crease or a point that remeshing keeps and
// segmentation must not cut.
#pragma once

#include "mesh/surface_mesh.h"

#include <vector>

namespace lwr {

//! Faces with a smaller angle (degrees) are needles, whose normals define sharp edges only when
//! a neighbour is coplanar with them within kCoplanarNeighbourDeg.
constexpr double kReliableNormalAngleDeg = 5.0;
constexpr double kCoplanarNeighbourDeg = 5.0;

//! Whether interior edge e is sharp: the normals of its two faces differ by more than angle_deg
//! and both normals mean something (see kReliableNormalAngleDeg). False on borders.
bool is_sharp_edge(const SurfaceMesh& m, int e, double angle_deg);

//! A border or a user's line turning by more than this (degrees) at a vertex makes it a corner:
//! sliding along the line would cut the turn off.
constexpr double kCornerTurnDeg = 30;

//! The corners of \p m, in increasing order: vertices where more than two lines meet, or where
//! two meet and turn by more than kCornerTurnDeg. Lines: border edges, edges flagged is_feature
//! and edges between faces of different labels. Sharp edges are not (unless flagged): on scans
//! they come in short zigzag runs whose turns are no corners (fixing them costs elephant a
//! Hausdorff distance of 0.32 % against 0.24 %), and cone points off every line are no corners
//! either (on scans most are noise, and fixing them costs the angles around them).
//! Remeshing keeps corners where they are.
std::vector<int> corner_vertices(const SurfaceMesh& m);

//! An interior vertex whose angles sum to 360 degrees minus more than this (or plus) is a cone
//! point: the tip of a coarse polyhedron's corner, which any remesh vertex moving on the faces
//! around it cuts off. (A scan has cone points too, at spikes of noise or small tips the remesh
//! follows: the remesher pins a cone only where it measures the cut, see remesh().)
constexpr double kConeDefectDeg = 40;

//! The interior vertices of \p m, in increasing order, whose angle defect exceeds kConeDefectDeg
//! and which stand more than \p min_height off the mean of their neighbours along the normal of
//! their faces (the tip's height: a noise spike of a scan is low, a polyhedron's corner is not).
std::vector<int> cone_vertices(const SurfaceMesh& m, double min_height = 0);

//! Bends below this (degrees) are no creases however long their edges: a scan's gentle curvature.
constexpr double kMinCreaseDeg = 10;
//! A feature whose cut at the input's scale (see ScaleFeatures) is within this many error bounds
//! is left to the remesh's error control, which shortens the edges where chords cut (a coarse
//! smooth surface, knot1's tube: every edge bent by 22 degrees, none a crease); beyond it the
//! feature is the shape's own (a coarse polyhedron's edge, a CAD part's outline).
constexpr double kFeatureCutBounds = 4;
//! How far a chord between points half of \p length away on either side of a bend passes from
//! it, for \p sin_half_angle = sin(a / 2) of the bend's angle a.
inline double bend_cut(double length, double sin_half_angle) { return 0.5 * length * sin_half_angle; }

//! The features of \p m that a remesh at its own scale cuts by more than kFeatureCutBounds *
//! \p max_error unless it keeps them. The scale of an edge or a turn is its own length, at most
//! the mean edge length (a remesh's edges are about as long): a chord between points half that
//! far on either side of a bend by angle a (of the surface's normals, or of a line) passes
//! length / 2 * sin(a / 2) from it. So only a coarse mesh has such features: at the default
//! bound (0.2 % of the diagonal) its mean edge is over 1.6 % of the diagonal.
struct ScaleFeatures {
    //! Interior edges bent by more than kMinCreaseDeg (with reliable normals, is_sharp_edge())
    //! whose chord cut is beyond the bound, which make no wedge sharper than min_angle_deg with
    //! another line and continue into another such edge or a border at one end at least, in
    //! increasing order.
    std::vector<int> creases;
    //! Vertices, in increasing order, where more than two lines (those creases and border edges)
    //! meet, where one ends, where two meet and turn by more than kCornerTurnDeg or by a cut
    //! beyond the bound. (Cone points off every line are left to remesh(), which pins those it
    //! cuts.)
    std::vector<int> corners;
};
//! Creases that make a wedge sharper than \p min_angle_deg with the next line around a vertex are
//! left out (kept, they would pin triangles that narrow).
//! \pre max_error > 0 (infinity: only the turns over kCornerTurnDeg and the junctions count)
ScaleFeatures scale_features(const SurfaceMesh& m, double max_error, double min_angle_deg = 0);

}  // namespace lwr
