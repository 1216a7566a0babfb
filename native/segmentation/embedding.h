// Internal machinery of segmentation shared by refine.cpp and cut.cpp: a curve as a polyline, the
// mesh operations with change tracking, predicted quality of each operation, and the joining of
// two curve vertices by a chain of constrained edges. Not part of the public API.
#pragma once

#include "livewire/curve.h"
#include "mesh/progress.h"
#include "mesh/surface_mesh.h"
#include "segmentation/segmentation.h"
#include "spatial/aabb_tree.h"

#include <map>
#include <vector>

namespace lwr::segmentation_detail {

//! A curve as a polyline with parameter s: s = i + u lies between point i and point i + 1
//! (modulo the point count for a closed curve).
struct Polyline {
    std::vector<Vec3> p;
    bool closed = false;

    int segments() const { return static_cast<int>(p.size()) - (closed ? 0 : 1); }
    Vec3 at(double s) const;
    struct Nearest {
        double s = 0;
        Vec3 point = Vec3::Zero();
        double distance = 0;
    };
    //! Nearest point to q with s in [lo, hi].
    Nearest nearest(const Vec3& q, double lo, double hi) const;
};

//! Triangles before or after an operation as the clean-up judges them: how many have an angle
//! below min_angle and are not input triangles (every triangle an operation makes counts), and
//! the smallest angle of them all.
struct Tally {
    int bad = 0;
    double worst = 180;
    bool valid = true;                                   //!< no triangle folds or degenerates
    double angle() const { return valid ? worst : -1; }  //!< the smallest angle, -1 if not valid
};

//! `after` is better than `before`: fewer bad triangles, or as many and a larger smallest angle.
bool improves(const Tally& after, const Tally& before);

//! One choice for resolving a crossing, with the triangles it replaces and the ones it makes.
struct Option {
    enum class Kind { Flip, Move, Split } kind;
    int element;  //!< edge for Flip and Split, vertex for Move
    Vec3 point;
    double s;
    Tally before, after;
};

//! Whether the option choose() picked (-1: none) adds bad triangles: every choice would.
inline bool adds_bad(const std::vector<Option>& options, int pick) {
    return pick < 0 || options[pick].after.bad > options[pick].before.bad;
}

//! A mesh being cut along curves: the operations record which vertices lie on which curve and
//! which faces changed, so that quality checks can tell new triangles from input ones.
class Embedding {
public:
    Embedding(SurfaceMesh& mesh, int n_curves, double min_angle_deg, bool by_quality, double snap_fraction);
    Embedding(const Embedding&) = delete;
    ~Embedding();  //!< removes its properties from the mesh

    SurfaceMesh& mesh;
    const double min_angle;
    const bool by_quality;  //!< Refine: prefer flips and moves, avoid small angles; Cut: split
    const double snap_fraction;

    // Properties of the mesh, following its operations.
    VertexProperty<int> curve_of;        //!< curve the vertex lies on, or -1
    VertexProperty<double> s_of;         //!< its parameter on that curve
    VertexProperty<uint8_t> pinned;      //!< junction or end of an open curve: never moved
    VertexProperty<uint8_t> moved;       //!< input vertex translated
    FaceProperty<uint8_t> face_changed;  //!< made or changed by an operation
    std::vector<int> changed_faces;      //!< those faces, in the order they changed (may be deleted since)
    //! Per curve: (s, vertex) of the vertices put on it, unordered; joined by connect_chains().
    std::vector<std::vector<std::pair<double, int>>> chains;
    int added = 0, removed = 0, moved_count = 0, gaps = 0;
    int connect_budget = 0;       //!< connect() calls left (set by connect_chains)
    double detour_tolerance = 0;  //!< how far from the curve a detour() may run
    //! Refine: the input surface, and the squared distance from it that no new triangle's
    //! centroid or edge midpoint may exceed (an operation that would is not valid).
    const AabbTree* input_surface = nullptr;
    double surface_tolerance_sq = 0;
    //! The caller's progress, and the share [progress_from, progress_to] of it that the
    //! embedding's steps cover: report(t) reports t in [0, 1] of that share.
    Progress progress;
    double progress_from = 0, progress_to = 1;
    void report(double t) const { report_progress(progress, progress_from + t * (progress_to - progress_from)); }

    void put_on_curve(int v, int curve, double s, bool pin);
    bool on_curve(int v) const { return curve_of[v] >= 0; }
    //! A vertex that may be translated: not on a curve, not on the mesh border, not on a crease
    //! (moving it would cut the crease).
    bool movable(int v) const { return !on_curve(v) && !mesh.is_border_vertex(v) && !on_crease(v); }
    //! Whether v has a sharp edge that is not a chain edge: a crease it must not leave.
    bool on_crease(int v) const;

    void move(int v, const Vec3& p);
    int split(int e, const Vec3& p);
    void flip(int e);
    void collapse(int h);
    void apply(const Option& o, int curve);  //!< new or moved vertex put on `curve` at o.s

    //! Predictions: the triangles an operation would make (Tally::valid false if one folds or
    //! degenerates, or the operation is not allowed), and the ones it would replace.
    Tally tally_after_move(int v, const Vec3& p) const;
    Tally tally_after_split(int e, const Vec3& p) const;
    Tally tally_after_flip(int e) const;
    Tally tally_after_collapse(int h) const;  //!< replaces tally_around(from_vertex(h))
    Tally tally_around(int v) const;
    Tally tally_of_edge(int e) const;
    double shortest_edge_around(int v) const;  //!< over the edges of the faces around v

    //! An option with its tallies (Flip: point and s unused).
    Option option(Option::Kind kind, int element, const Vec3& point = Vec3::Zero(), double s = 0) const;
    //! Refine: the first option (in the order given) whose triangles all reach min_angle, else
    //! the one adding the fewest bad triangles (then: the largest smallest angle); Cut: the first
    //! valid one. -1 if none is valid.
    int choose(const std::vector<Option>& options) const;

    //! Joins vertices a and b, both on curve c at sa < sb, by constrained edges, inserting
    //! curve vertices as needed. Counts a gap when it cannot.
    void connect(const Polyline& curve, int c, int a, double sa, int b, double sb, int depth = 0);

    //! The shortest path of existing edges from a to b (both on curve c, sa < sb) whose vertices
    //! and edge midpoints lie within detour_tolerance of the curve between them, avoiding other
    //! curves; empty if the bounded search finds none.
    std::vector<int> detour(const Polyline& curve, int c, int a, double sa, int b, double sb) const;

    //! Joins the vertices of every chain in order of s (the last to the first if closed),
    //! reporting report(from) .. report(to) along the way.
    void connect_chains(const std::vector<Polyline>& curves, double from = 0, double to = 1);

private:
    //! Adds a triangle an operation would make; it must keep the orientation of ref0 and ref1.
    void add_new(Tally& t, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& ref0, const Vec3& ref1) const;
    void add_face(Tally& t, int f) const;  //!< adds an existing face
    void mark_changed(int f);
};

//! A face holding both curve points (the points must be valid), or -1.
int common_face(const SurfaceMesh& mesh, const CurvePoint& a, const CurvePoint& b);

//! Refine: the paper's operations (Sec. 3.2). `curves` already validated, `lines` their polylines.
void refine(Embedding& emb, const std::vector<Curve>& curves, const std::vector<Polyline>& lines,
            const SegmentOptions& options);
//! Cut: every curve point becomes a vertex, crossed faces are split.
void cut(Embedding& emb, const std::vector<Curve>& curves, const std::vector<Polyline>& lines);

//! Inserts points given on input edges (v0, v1, t) into a mesh whose only topology changes are
//! such insertions: finds the piece of the input edge that holds t now.
class EdgePointInserter {
public:
    //! The current edge holding input-edge point (v0, v1, t), and the vertex already there (or -1).
    struct Place {
        int edge = -1;
        int vertex = -1;
    };
    Place locate(const SurfaceMesh& mesh, int v0, int v1, double t) const;
    //! Records that vertex v was inserted at t on input edge (v0, v1).
    void record(int v0, int v1, double t, int v);

private:
    std::map<std::pair<int, int>, std::vector<std::pair<double, int>>> inserted_;
};

}  // namespace lwr::segmentation_detail
