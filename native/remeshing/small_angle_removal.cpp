#include "remeshing/small_angle_removal.h"

#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "remeshing/local_editing.h"
#include "remeshing/quality_optimization.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lwr {

namespace {

// Recently inserted vertices that collapses must not remove again (the tabu list of Hu et al.).
constexpr int kTabuSize = 16;
// How often one face may be processed within one pass.
constexpr int kMaxVisitsPerPass = 12;
// Rings around a stuck face whose vertices are relocated before the next pass.
constexpr int kLoosenRings = 3;
// Relative distance from a line's direction within which a vertex counts as on it.
constexpr double kStraightTolerance = 1e-9;
// Longest-edge propagation depth (Rivara).
constexpr int kMaxLeppDepth = 32;
// Repair attempts (a bad face tried, a vertex relocation tried) over all passes: this many
// per face of the start mesh, plus a constant that lets a small mesh split its way out of long
// thin faces. The shared meshes do not reach it; a remesh that is mostly needles (a fold across
// a thin part) would otherwise be revisited pass after pass for almost no gain.
constexpr double kAttemptsPerFace = 0.5;
constexpr long kAttemptsBase = 20000;
// Share of the progress for the repair passes (advancing with each face repaired); the quality
// sweeps, which take as long on a big mesh, report the rest sweep by sweep.
constexpr double kRepairShare = 0.5;

//! The halfedge of f whose start is the corner of f's smallest angle when that angle, below theta,
//! lies between two constrained edges of f at a vertex that cannot move (at an input corner
//! sharper than theta, no operation can lift it; the report counts these); else kInvalid. The
//! repair still tries such faces: along a scan's border polyline, collapses and relocations
//! next to the corner often do lift it.
int pinned_corner(const LocalEditor& ed, int f) {
    const SurfaceMesh& m = ed.mesh();
    const int h0 = m.halfedge_of_face(f);
    int constrained = 0;  // cheap test first: most faces have no constrained edge
    for (int g = h0, k = 0; k < 3; ++k, g = m.next(g)) constrained += ed.constrained(SurfaceMesh::edge(g));
    if (constrained < 2) return kInvalid;
    int h = h0, corner = -1;
    double smallest = 181;
    do {  // the corner at from_vertex(h), between edge(h) and edge(prev(h))
        const int hp = m.prev(h);
        const double a =
            triangle_angles(m.position(m.from_vertex(h)), m.position(m.to_vertex(h)), m.position(m.from_vertex(hp)))[0];
        if (a < smallest) smallest = a, corner = h;
        h = m.next(h);
    } while (h != h0);
    const bool pinned = smallest < ed.theta() && ed.constrained(SurfaceMesh::edge(corner)) &&
                        ed.constrained(SurfaceMesh::edge(m.prev(corner))) &&
                        ed.freedom(m.from_vertex(corner)) == Freedom::Fixed;
    return pinned ? corner : kInvalid;
}

//! Whether the constrained edge of halfedge h (out of a fixed vertex) starts a line that runs
//! straight to the next vertex that cannot move, over a reference straight under it too: its
//! sliding vertices can only move along it, and a split's point, projected, stays on it.
bool straight_line(LocalEditor& ed, int h) {
    const SurfaceMesh& m = ed.mesh();
    const Vec3 origin = m.position(m.from_vertex(h));
    const Vec3 dir = (m.position(m.to_vertex(h)) - origin).normalized();
    const int start = m.from_vertex(h);
    auto off_line = [&](const Vec3& p) {
        const Vec3 d = p - origin;
        return dir.cross(d).norm() > kStraightTolerance * d.norm();
    };
    for (int steps = 0; steps < m.vertices_size(); ++steps) {
        const int v = m.to_vertex(h);
        const Vec3 mid = 0.5 * (m.position(m.from_vertex(h)) + m.position(v));
        if (off_line(m.position(v)) || off_line(ed.bound().project(mid))) return false;
        if (v == start || ed.freedom(v) != Freedom::Slide) return true;
        int next = -1;
        m.for_each_outgoing(v, [&](int g) {
            if (SurfaceMesh::edge(g) != SurfaceMesh::edge(h) && ed.constrained(SurfaceMesh::edge(g))) next = g;
        });
        if (next < 0) return true;
        h = next;
    }
    return true;
}

//! Whether f's small angle is pinned (pinned_corner()) between two straight lines: sliding
//! their vertices keeps it, so no operation lifts it.
bool hopeless_small_angle(LocalEditor& ed, int f) {
    const int corner = pinned_corner(ed, f);
    return corner != kInvalid && straight_line(ed, corner) &&
           straight_line(ed, SurfaceMesh::opposite(ed.mesh().prev(corner)));
}

//! The repair: bad faces, worst angle score first, each by collapse, flip, relocation or split.
class SmallAngleRepair {
public:
    explicit SmallAngleRepair(LocalEditor& editor)
        : ed_(editor),
          m_(editor.mesh()),
          theta_(editor.theta()),
          visits_(m_.add_property<FaceProperty<int>>("repair:visits")) {}
    SmallAngleRepair(const SmallAngleRepair&) = delete;
    ~SmallAngleRepair() { m_.remove_property(visits_); }

    //! Processes the bad faces once, lowest face_score() first; returns whether anything changed.
    bool pass(double fraction, long& budget) {
        ed_.set_fraction(fraction);
        for (int f = 0; f < m_.faces_size(); ++f)
            if (!m_.is_deleted_face(f)) push(f);
        std::fill(visits_.vector().begin(), visits_.vector().end(), 0);
        bool changed = false;
        long pops = 0;
        while (!queue_.empty() && budget > 0) {
            const auto [score, f] = queue_.top();
            queue_.pop();
            if ((++pops & 511) == 0) report_progress(ed_.progress(), ed_.fraction());
            if (f >= m_.faces_size() || m_.is_deleted_face(f) || ed_.face_score(f) != score) continue;
            if (visits_[f]++ >= kMaxVisitsPerPass) continue;
            // A hopeless face's repair finds small gains in its ring for ever (a sheet's sliver
            // parts, a star's tips) and would take the attempts of every other face.
            if (hopeless_small_angle(ed_, f)) {
                visits_[f] = kMaxVisitsPerPass;
                continue;
            }
            if (!attempt()) break;
            if (improve(f)) {
                changed = true;
                --budget;
                ed_.set_fraction(std::min(ed_.fraction() + repair_step, kRepairShare));
            }
        }
        queue_ = {};
        return changed;
    }

    //! When a pass is stuck: relocates the vertices within kLoosenRings rings of every bad face (each
    //! where that raises its ring's smallest angle), to give the next pass room. Returns whether
    //! anything moved.
    bool loosen() {
        std::vector<int> region;
        for (int f = 0; f < m_.faces_size(); ++f) {
            if (m_.is_deleted_face(f) || ed_.face_score(f) >= theta_) continue;
            const auto corners = m_.face_vertices(f);
            std::vector<int> ring(corners.begin(), corners.end());
            for (int round = 0; round < kLoosenRings; ++round) {
                const size_t n = ring.size();
                for (size_t i = 0; i < n; ++i)
                    m_.for_each_outgoing(ring[i], [&](int h) { ring.push_back(m_.to_vertex(h)); });
            }
            region.insert(region.end(), ring.begin(), ring.end());
        }
        std::sort(region.begin(), region.end());
        region.erase(std::unique(region.begin(), region.end()), region.end());
        bool moved = false;
        for (int v : region) {
            if (attempts_left <= 0) break;
            moved |= relocate(v);
        }
        return moved;
    }

    int collapses = 0, flips = 0, splits = 0, relocations = 0;
    long split_budget = 0;
    long attempts_left = 0;  //!< repair attempts still allowed (kAttemptsPerFace)
    double repair_step = 0;  //!< progress of one repaired face

private:
    //! Counts one repair attempt (and reports progress now and then); false once none is left.
    bool attempt() {
        ed_.tick();
        if (attempts_left <= 0) return false;
        --attempts_left;
        return true;
    }

    void push(int f) {
        const double a = ed_.face_score(f);
        if (a < theta_) queue_.emplace(a, f);
    }
    void push_around(int v) {
        if (!m_.is_deleted_vertex(v)) m_.for_each_face_of_vertex(v, [&](int f) { push(f); });
    }
    bool is_tabu(int v) const { return std::find(tabu_.begin(), tabu_.end(), v) != tabu_.end(); }

    // ---- one bad face -------------------------------------------------------------------------
    bool improve(int f) {
        if (try_collapse(f) || try_flips(f) || try_relocations(f) || try_split(f)) return true;
        return false;
    }

    //! The halfedge of f opposite its smallest angle.
    int halfedge_opposite_smallest_angle(int f) const {
        const int h0 = m_.halfedge_of_face(f);
        int h = h0, best = h0;
        double best_angle = 181;
        do {
            // the corner opposite halfedge h is to_vertex(next(h))
            const int hn = m_.next(h);
            const auto t = triangle_angles(m_.position(m_.to_vertex(hn)), m_.position(m_.from_vertex(h)),
                                           m_.position(m_.to_vertex(h)));
            if (t[0] < best_angle) {
                best_angle = t[0];
                best = h;
            }
            h = hn;
        } while (h != h0);
        return best;
    }

    // ---- collapse -----------------------------------------------------------------------------
    //! Triangles after moving v0 (removed) and v1 (kept) to p, with the faces of the patch.
    void collapse_patch(int h, const Vec3& p, std::vector<int>& old_faces, std::vector<Tri>& tris) const {
        const int v0 = m_.from_vertex(h), v1 = m_.to_vertex(h);
        old_faces.clear();
        tris.clear();
        for (int v : {v0, v1}) {
            const int other = v == v0 ? v1 : v0;
            m_.for_each_outgoing(v, [&](int g) {
                if (m_.is_border_halfedge(g)) return;
                const int f = m_.face(g);
                const int a = m_.to_vertex(g), b = m_.to_vertex(m_.next(g));
                if (a == other || b == other) {
                    if (v == v0) old_faces.push_back(f);  // disappears; count it once
                    return;
                }
                old_faces.push_back(f);
                tris.push_back({p, m_.position(a), m_.position(b), m_.face_normal(f)});
            });
        }
    }
    bool wing_edges_free(int h) const {
        for (int g : {h, SurfaceMesh::opposite(h)}) {
            if (m_.is_border_halfedge(g)) continue;
            if (ed_.constrained(SurfaceMesh::edge(m_.next(g))) || ed_.constrained(SurfaceMesh::edge(m_.prev(g))))
                return false;
        }
        return true;
    }
    //! Collapses the edge opposite f's smallest angle, else one of its other edges.
    bool try_collapse(int f) {
        const int h = halfedge_opposite_smallest_angle(f);
        return try_collapse_edge(h) || try_collapse_edge(m_.next(h)) || try_collapse_edge(m_.prev(h));
    }
    //! Collapses edge(h) into either end or its midpoint, whichever gives the larger angle.
    bool try_collapse_edge(int h) {
        const int e = SurfaceMesh::edge(h);
        const bool along = ed_.constrained(e);
        if (!wing_edges_free(h)) return false;
        const int va = m_.from_vertex(h), vb = m_.to_vertex(h);
        const Freedom fa = ed_.freedom(va), fb = ed_.freedom(vb);
        auto removable = [&](int v, Freedom fr) {
            return !is_tabu(v) && (fr == Freedom::Free || (fr == Freedom::Slide && along));
        };
        struct Option {
            int h;
            Vec3 p;
            bool moves_kept;
        };
        std::vector<Option> options;
        if (removable(va, fa) && m_.is_collapse_ok(h)) options.push_back({h, m_.position(vb), false});
        if (removable(vb, fb) && m_.is_collapse_ok(SurfaceMesh::opposite(h)))
            options.push_back({SurfaceMesh::opposite(h), m_.position(va), false});
        if (removable(va, fa) && removable(vb, fb) && fa == fb && m_.is_collapse_ok(h)) {
            const Vec3 mid = 0.5 * (m_.position(va) + m_.position(vb));
            options.push_back({h, fa == Freedom::Free ? ed_.bound().project(mid) : mid, true});
        }
        std::vector<int> old_faces;
        std::vector<Tri> tris;
        int best = -1;
        double best_score = -1;
        for (int i = 0; i < static_cast<int>(options.size()); ++i) {
            const Option& o = options[i];
            collapse_patch(o.h, o.p, old_faces, tris);
            if (tris.empty()) continue;
            const double before = ed_.min_face_score(old_faces), after = ed_.candidate_score(tris);
            if (after < before + kMinGain || after <= best_score) continue;
            if (!ed_.bound().within_error(tris, {o.p}, old_faces)) continue;
            best = i;
            best_score = after;
        }
        if (best < 0) return false;
        const Option& o = options[best];
        const int kept = m_.to_vertex(o.h);
        collapse_patch(o.h, o.p, old_faces, tris);
        ErrorBound::Taken taken = ed_.bound().take_samples(old_faces);
        m_.set_position(kept, o.p);
        m_.collapse(o.h);
        ed_.bound().give_samples(taken, ed_.faces_of(kept));
        ++collapses;
        push_around(kept);
        return true;
    }

    // ---- flip ---------------------------------------------------------------------------------
    //! Flips e when that raises the smallest angle of its two faces.
    bool try_flip(int e) {
        if (!ed_.flippable(e)) return false;
        const LocalEditor::FlipCandidate c = ed_.flip_candidate(e);
        if (ed_.candidate_score(c.tris) < ed_.min_face_score(c.faces) + kMinGain || !ed_.flip_within_error(e, c))
            return false;
        ++flips;
        push(c.faces[0]);
        push(c.faces[1]);
        return true;
    }
    //! Flips one of the edges of f next to its smallest angle (longer first), else the third
    //! edge, else an edge at the small corner (which lowers its valence).
    bool try_flips(int f) {
        const int h_short = halfedge_opposite_smallest_angle(f);
        int h1 = m_.next(h_short), h2 = m_.next(h1);
        if (m_.edge_length(SurfaceMesh::edge(h2)) > m_.edge_length(SurfaceMesh::edge(h1))) std::swap(h1, h2);
        if (try_flip(SurfaceMesh::edge(h1)) || try_flip(SurfaceMesh::edge(h2)) || try_flip(SurfaceMesh::edge(h_short)))
            return true;
        std::vector<int> edges;
        m_.for_each_outgoing(m_.to_vertex(m_.next(h_short)), [&](int h) { edges.push_back(SurfaceMesh::edge(h)); });
        for (int e : edges)
            if (try_flip(e)) return true;
        return false;
    }

    // ---- relocation ---------------------------------------------------------------------------
    //! Moves v where that raises the smallest angle score of its ring.
    bool relocate(int v) {
        // Each relocation is an attempt: a face's repair may relocate its corners' whole ring,
        // each trying dozens of positions.
        if (!attempt() || !ed_.relocate(v, Objective::Angle)) return false;
        ++relocations;
        push_around(v);
        return true;
    }
    //! Relocates the corners of f, then their neighbours and the corners again.
    bool try_relocations(int f) {
        const auto corners = m_.face_vertices(f);
        bool moved = false;
        for (int v : corners) moved |= relocate(v);
        if (!m_.is_deleted_face(f) && ed_.face_score(f) < theta_) {
            std::vector<int> ring;
            for (int v : corners) m_.for_each_outgoing(v, [&](int h) { ring.push_back(m_.to_vertex(h)); });
            std::sort(ring.begin(), ring.end());
            ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
            bool any = false;
            for (int w : ring)
                if (std::find(corners.begin(), corners.end(), w) == corners.end()) any |= relocate(w);
            if (any)
                for (int v : corners) relocate(v);
            moved |= any;
        }
        return moved;
    }

    // ---- split --------------------------------------------------------------------------------
    int longest_halfedge(int f) const {
        const int h0 = m_.halfedge_of_face(f);
        int best = h0;
        for (int h = m_.next(h0); h != h0; h = m_.next(h))
            if (m_.edge_length(SurfaceMesh::edge(h)) > m_.edge_length(SurfaceMesh::edge(best))) best = h;
        return best;
    }
    //! Splits the terminal edge of f's longest-edge propagation path at its midpoint projected
    //! onto the reference, then flips and relocates around the new vertex.
    bool try_split(int f) {
        if (split_budget <= 0) return false;
        int h = longest_halfedge(f);
        for (int depth = 0; depth < kMaxLeppDepth; ++depth) {
            const int o = SurfaceMesh::opposite(h);
            if (m_.is_border_halfedge(o)) break;
            const int g = longest_halfedge(m_.face(o));
            if (SurfaceMesh::edge(g) == SurfaceMesh::edge(h) ||
                m_.edge_length(SurfaceMesh::edge(g)) <= m_.edge_length(SurfaceMesh::edge(h)))
                break;
            h = g;
        }
        // Splitting the edge across a wedge narrower than 2 theta between two constrained edges
        // at a vertex that cannot move would divide it: a half narrower than theta, unrepairable.
        for (int g : {h, SurfaceMesh::opposite(h)}) {
            if (m_.is_border_halfedge(g)) continue;
            const int n = m_.next(g), p = m_.prev(g), apex = m_.to_vertex(n);
            if (ed_.constrained(SurfaceMesh::edge(n)) && ed_.constrained(SurfaceMesh::edge(p)) &&
                ed_.freedom(apex) == Freedom::Fixed &&
                triangle_angles(m_.position(apex), m_.position(m_.from_vertex(g)), m_.position(m_.to_vertex(g)))[0] <
                    2 * theta_)
                return false;
        }
        const int e = SurfaceMesh::edge(h);
        const Vec3& u = m_.position(m_.from_vertex(h));
        const Vec3& w = m_.position(m_.to_vertex(h));
        // Projected also on a border or feature edge: its chord may stray from the reference
        // between the samples checked when it was made, and the projection pulls it back.
        const Vec3 p = ed_.bound().project(0.5 * (u + w));
        // A split of a constrained edge at f's pinned corner leaves there a copy of f half as
        // long with the same angle, which the next pass would split again, and so on without end
        // (a fan of faces down to the last bits of the coordinates). Only a projection that
        // opens the corner to theta makes it worth it.
        if (const int pin = pinned_corner(ed_, f);
            pin != kInvalid && (e == SurfaceMesh::edge(pin) || e == SurfaceMesh::edge(m_.prev(pin)))) {
            const int c = m_.from_vertex(pin);
            const int far = e == SurfaceMesh::edge(pin) ? m_.from_vertex(m_.prev(pin)) : m_.to_vertex(pin);
            if (triangle_angles(m_.position(c), p, m_.position(far))[0] < theta_) return false;
        }
        std::vector<Tri> tris;
        std::vector<int> old_faces;
        for (int g : {h, SurfaceMesh::opposite(h)}) {
            if (m_.is_border_halfedge(g)) continue;
            old_faces.push_back(m_.face(g));
            const Vec3& a = m_.position(m_.from_vertex(g));
            const Vec3& b = m_.position(m_.to_vertex(g));
            const Vec3& c = m_.position(m_.to_vertex(m_.next(g)));
            const Vec3 n = m_.face_normal(m_.face(g));
            tris.push_back({a, p, c, n});
            tris.push_back({p, b, c, n});
        }
        // The children lie between the old faces and p, which is on the reference; sampling them
        // would test points of the old faces that were never sampled, and block the very split
        // that brings a coarse patch closer to the reference.
        // Only validity counts here: a child wider than max_angle has a negative score yet is
        // what the next split of its long edge repairs.
        if (ed_.candidate_score(tris) == LocalEditor::kInvalidScore ||
            !ed_.bound().within_error(tris, {p}, old_faces, false))
            return false;
        ErrorBound::Taken taken = ed_.bound().take_samples(old_faces);
        const int x = m_.split(e, p);
        ed_.bound().give_samples(taken, ed_.faces_of(x));
        ++splits;
        --split_budget;
        tabu_.push_back(x);
        if (static_cast<int>(tabu_.size()) > kTabuSize) tabu_.erase(tabu_.begin());
        std::vector<int> link;
        m_.for_each_outgoing(x, [&](int g) {
            if (!m_.is_border_halfedge(g)) link.push_back(SurfaceMesh::edge(m_.next(g)));
        });
        for (int le : link) try_flip(le);
        relocate(x);
        push_around(x);
        if (!m_.is_deleted_face(f)) push(f);
        return true;
    }

    LocalEditor& ed_;
    SurfaceMesh& m_;
    const double theta_;
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue_;
    FaceProperty<int> visits_;  // per face: times processed in this pass
    std::vector<int> tabu_;
};

struct AngleCount {
    int bad = 0;   //!< below theta
    int wide = 0;  //!< above max_angle
    double min_angle = 180;
};

AngleCount count_bad(const SurfaceMesh& mesh, double theta, double max_angle) {
    AngleCount c;
    for (int f = 0; f < mesh.faces_size(); ++f) {
        if (mesh.is_deleted_face(f)) continue;
        const auto t = mesh.face_vertices(f);
        const AngleRange r = triangle_angle_range(mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]));
        c.bad += r.min < theta;
        c.wide += r.max > max_angle;
        c.min_angle = std::min(c.min_angle, r.min);
    }
    return c;
}

}  // namespace

SmallAngleReport remove_small_angles(SurfaceMesh& mesh, const AabbTree& reference, const SmallAngleOptions& options) {
    validate(options);
    const auto start = std::chrono::steady_clock::now();
    double max_error = options.max_error;
    // The tree does not expose its box; the mesh approximates the reference, so its box serves.
    if (max_error == 0) max_error = resolve_max_error(max_error, bounding_box_diagonal(mesh.points()));

    SmallAngleReport report;
    const double max_angle = options.max_angle_deg;
    const AngleCount before = count_bad(mesh, options.min_angle_deg, max_angle);
    report.bad_before = before.bad;
    report.wide_before = before.wide;
    report.min_angle_before = before.min_angle;

    if (mesh.has_garbage()) mesh.garbage_collection();
    LocalEditor editor(mesh, reference, options.min_angle_deg, max_angle, max_error, options.reference_points,
                       options.progress);
    SmallAngleRepair repair(editor);
    repair.split_budget = 2L * mesh.n_faces() + 100;  // the constant lets a tiny mesh grow; no more
    long budget = 50L * mesh.n_faces() + 1000;        // accepted operations, over all passes
    repair.attempts_left = static_cast<long>(kAttemptsPerFace * mesh.n_faces()) + kAttemptsBase;
    const int bad_start = before.bad + before.wide;
    repair.repair_step = kRepairShare / std::max(bad_start, 1);
    int bad = bad_start;
    while (bad > 0 && report.passes < options.max_passes && budget > 0 && repair.attempts_left > 0) {
        const double fraction = kRepairShare * (1.0 - static_cast<double>(bad) / bad_start);
        report_progress(options.progress, fraction);
        ++report.passes;
        const bool changed = repair.pass(fraction, budget);
        const AngleCount now = count_bad(mesh, options.min_angle_deg, max_angle);
        bad = now.bad + now.wide;
        if (!changed && (bad == 0 || !repair.loosen())) break;
    }
    report.attempts_exhausted = repair.attempts_left <= 0;
    QualityOptimizationOptions quality;
    quality.sweeps = options.quality_sweeps;
    editor.set_fraction(kRepairShare);
    // The quality pass only polishes: beyond the bound it would move as freely as the repair and
    // run every sweep on a big mesh, for faces that already have every angle in range.
    editor.bound().set_patch_allowance(false);
    editor.bound().set_drift(kQualityDrift);
    const QualityOptimizationReport optimized = optimize_quality(editor, quality);
    report.quality_moves = optimized.sweep_moves + optimized.worst_moves;
    report.quality_seconds = optimized.seconds;
    mesh.garbage_collection();
    report_progress(options.progress, 1.0);

    const AngleCount after = count_bad(mesh, options.min_angle_deg, max_angle);
    report.bad_after = after.bad;
    for (int f = 0; f < mesh.faces_size(); ++f) report.pinned_after += pinned_corner(editor, f) != kInvalid;
    report.wide_after = after.wide;
    report.min_angle_after = after.min_angle;
    report.collapses = repair.collapses;
    report.flips = repair.flips;
    report.splits = repair.splits;
    report.relocations = repair.relocations;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace lwr
