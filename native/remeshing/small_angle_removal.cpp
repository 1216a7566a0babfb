#include "remeshing/small_angle_removal.h"

#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "mesh/parallel.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lwr {

namespace {

// The least rise of a local minimum angle (degrees) that counts as an improvement, so that no
// endless chain of negligible gains can run.
constexpr double kMinGain = 1e-3;
// Likewise for the quality Q of the faces a move of the quality pass replaces: their summed Q, or
// in the worst-first pass their smallest. (1e-2 left fandisk adaptive's mean below plain RAR's.)
constexpr double kMinQualityGain = 1e-3;
// Rounds of the worst-first pass over the faces below its bar.
constexpr int kWorstRounds = 3;
// The quality pass keeps the surface within this fraction of max_error: the rest is margin for
// what lies between the samples (the sampled Hausdorff distance sees more).
constexpr double kQualityErrorFraction = 0.7;
// A triangle an operation creates may turn at most acos(0.5) = 60 degrees from the one it replaces.
constexpr double kFoldCos = 0.5;
// Recently inserted vertices that collapses must not remove again (the tabu list of Hu et al.).
constexpr int kTabuSize = 16;
// How often one face may be processed within one pass.
constexpr int kMaxVisitsPerPass = 12;
// Relocation search around the Laplacian centre: step lengths (fractions of the local edge
// length, the paper's d = 1, 1/2, 1/4, 1/6, ..., eps) and the number of directions.
constexpr std::array<double, 9> kRelocationSteps = {1.0,       1.0 / 2,  1.0 / 4,  1.0 / 6, 1.0 / 8,
                                                    1.0 / 12, 1.0 / 16, 1.0 / 32, 1.0 / 64};
constexpr int kDirections = 8;
// Positions tried along a border / feature edge, as fractions of the edge.
constexpr std::array<double, 6> kSlideSteps = {1.0 / 2, 1.0 / 3, 1.0 / 4, 1.0 / 6, 1.0 / 8, 1.0 / 16};
// Rings around a stuck face whose vertices are relocated before the next pass.
constexpr int kLoosenRings = 3;
// Longest-edge propagation depth (Rivara).
constexpr int kMaxLeppDepth = 32;
// Repair attempts (a bad face tried, a vertex relocated by loosen()) over all passes: this many
// per face of the start mesh, plus a constant for tiny meshes. The shared meshes need under 0.02
// per face; a remesh that is mostly needles (a fold across a thin part) would otherwise be
// revisited pass after pass for almost no gain.
constexpr double kAttemptsPerFace = 0.5;
constexpr long kAttemptsBase = 1000;
// Loops report progress (and honour a cancel) every this many steps.
constexpr int kProgressEvery = 64;
// Share of the progress for the repair passes (advancing with each face repaired); the quality
// sweeps, which take as long on a big mesh, report the rest sweep by sweep.
constexpr double kRepairShare = 0.5;

//! How a vertex may move.
enum class Freedom { Free, Slide, Fixed };

//! What a relocation maximises over the vertex's ring: the smallest angle (the repairs), or the
//! smallest quality Q with every angle in [theta, max_angle] (the worst-first pass).
enum class Objective { Angle, Quality };

//! Quality Q of the isosceles triangle with apex \p theta_deg: as narrow as allowed, otherwise as
//! good as that allows.
double isosceles_quality(double theta_deg) {
    const double t = theta_deg * M_PI / 180;
    return triangle_quality(Vec3(0, 0, 0), Vec3(std::sin(t / 2), std::cos(t / 2), 0),
                            Vec3(-std::sin(t / 2), std::cos(t / 2), 0));
}

//! A point of the reference that must stay within the bound of the mesh, or no farther than it starts.
struct Sample {
    Vec3 q;
    double start_sq;  //!< its squared distance to the start mesh
};

//! A triangle an operation would create, with the unit normal it must not turn away from.
struct Tri {
    Vec3 a, b, c;
    Vec3 normal_ref;
    //! One of a closed ring around a: edge (b, c) stays as it is and (c, a) is the next
    //! triangle's (a, b), so their midpoints need no check of their own.
    bool in_closed_ring = false;
};

class SmallAngleRemover {
public:
    //! \pre mesh has no garbage
    SmallAngleRemover(SurfaceMesh& mesh, const AabbTree& reference, double theta, double max_angle,
                      double max_error, const Points& reference_points)
        : m_(mesh), ref_(reference), theta_(theta), max_angle_(max_angle), max_error_sq_(max_error * max_error) {
        // Points of the reference that must stay within max_error of the mesh (or no farther than
        // they start): the start mesh's vertices and face centroids projected onto it, and the
        // caller's points of it (between the start mesh's samples of a coarse face the reference
        // may bend). Each rides on the face nearest to it, so that an operation needs to check
        // only those of the faces it replaces.
        const int nf = m_.faces_size(), nv = m_.vertices_size();
        const int n = nf + nv + static_cast<int>(reference_points.rows());
        const AabbTree start(m_.points(), m_.faces());
        std::vector<Sample> all(n);
        std::vector<int> face(n, kInvalid);
        parallel_for(n, [&](int i) {
            if (i >= nf && i < nf + nv && m_.is_isolated(i - nf)) return;
            const Vec3 q = i < nf ? project(centroid(i))
                           : i < nf + nv ? project(m_.position(i - nf))
                                         : Vec3(reference_points.row(i - nf - nv).transpose());
            const ClosestPoint cp = start.closest_point(q);
            all[i] = {q, cp.sq_distance};
            face[i] = cp.face;
        });
        samples_.resize(nf);
        for (int i = 0; i < n; ++i)
            if (face[i] != kInvalid) samples_[face[i]].push_back(all[i]);
    }

    //! Processes the bad faces once, smallest angle first; returns whether anything changed.
    bool pass(double fraction, long& budget) {
        fraction_ = fraction;
        for (int f = 0; f < m_.faces_size(); ++f)
            if (!m_.is_deleted_face(f)) push(f);
        visits_.assign(m_.faces_size(), 0);
        bool changed = false;
        long pops = 0;
        while (!queue_.empty() && budget > 0) {
            const auto [angle, f] = queue_.top();
            queue_.pop();
            if ((++pops & 511) == 0) report_progress(progress_, fraction_);
            if (f >= m_.faces_size() || m_.is_deleted_face(f) || face_angle(f) != angle) continue;
            if (visits_.size() < static_cast<size_t>(m_.faces_size())) visits_.resize(m_.faces_size(), 0);
            if (visits_[f]++ >= kMaxVisitsPerPass) continue;
            if (!attempt()) break;
            if (improve(f)) {
                changed = true;
                --budget;
                fraction_ = std::min(fraction_ + repair_step, kRepairShare);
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
            if (m_.is_deleted_face(f) || face_angle(f) >= theta_) continue;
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
            if (!attempt()) break;
            moved |= relocate(v);
        }
        return moved;
    }

    //! The quality pass: up to \p sweeps sweeps of flips and relocations (to the projected
    //! Laplacian centre, else halfway there) that raise the summed quality Q of the faces they
    //! replace, each accepted only when every new face has its angles within [theta, max_angle]
    //! and the error stays within kQualityErrorFraction of the bound. Returns the accepted moves.
    int improve_quality(int sweeps) {
        int total = 0;
        // Quality is not worth the error the repairs may spend: this pass keeps within a
        // fraction of the bound.
        limit_sq_ = kQualityErrorFraction * kQualityErrorFraction * max_error_sq_;
        // After the first sweep only what changed around is tried again.
        std::vector<char> active(m_.vertices_size(), 1), next(m_.vertices_size(), 0);
        auto touch = [&](int v) {
            next[v] = 1;
            m_.for_each_outgoing(v, [&](int h) { next[m_.to_vertex(h)] = 1; });
        };
        for (int sweep = 0; sweep < sweeps; ++sweep) {
            fraction_ = kRepairShare + (1 - kRepairShare) * sweep / sweeps;
            report_progress(progress_, fraction_);
            int moves = 0;
            for (int e = 0; e < m_.edges_size(); ++e) {
                if (m_.is_deleted_edge(e)) continue;
                const int h = SurfaceMesh::halfedge_of_edge(e, 0);
                const int a = m_.from_vertex(h), b = m_.to_vertex(h);
                if (!active[a] && !active[b]) continue;
                tick();
                if (quality_flip(e)) ++moves, touch(a), touch(b);
            }
            // Which vertices may gain, judged in parallel before the moves (the moves re-check).
            std::vector<char> may(m_.vertices_size(), 0);
            parallel_for(m_.vertices_size(), [&](int v) {
                GainCheck g;
                may[v] = active[v] && may_gain(v, g);
            });
            for (int v = 0; v < m_.vertices_size(); ++v) {
                if (!may[v]) continue;
                tick();
                if (quality_relocate(v)) ++moves, touch(v);
            }
            total += moves;
            if (moves == 0) break;
            active.swap(next);
            std::fill(next.begin(), next.end(), 0);
        }
        return sweeps > 0 ? total + lift_worst() : total;
    }

    int collapses = 0, flips = 0, splits = 0, relocations = 0;
    long split_budget = 0;
    long attempts_left = 0;  //!< repair attempts still allowed (kAttemptsPerFace)
    Progress progress_;
    double repair_step = 0;  //!< progress of one repaired face

private:
    //! Counts one repair attempt (and reports progress now and then); false once none is left.
    bool attempt() {
        tick();
        if (attempts_left <= 0) return false;
        --attempts_left;
        return true;
    }
    void tick() {
        if (++ticks_ % kProgressEvery == 0) report_progress(progress_, fraction_);
    }

    // ---- worst-first quality ------------------------------------------------------------------
    //! Summed quality favours the many; Q_min and AR_max are set by a few faces. This lifts the
    //! faces below isosceles_quality(theta), worst first, by flips and relocations that raise the
    //! smallest Q of the faces they replace. Returns the accepted moves.
    int lift_worst() {
        int total = 0;
        for (int round = 0; round < kWorstRounds; ++round) {
            std::vector<std::pair<double, int>> worst;
            for (int f = 0; f < m_.faces_size(); ++f)
                if (!m_.is_deleted_face(f)) {
                    const double q = quality_of(f);
                    if (q < worst_bar_) worst.emplace_back(q, f);
                }
            std::sort(worst.begin(), worst.end());
            int moves = 0;
            for (const auto& [q, f] : worst) {
                if (m_.is_deleted_face(f) || quality_of(f) != q) continue;
                tick();
                moves += lift_face(f);
            }
            total += moves;
            if (moves == 0) break;
        }
        return total;
    }
    //! One flip of an edge of f, else one relocation of a corner, that raises the smallest Q.
    bool lift_face(int f) {
        const auto corners = m_.face_vertices(f);
        int h = m_.halfedge_of_face(f);
        for (int k = 0; k < 3; ++k, h = m_.next(h))
            if (worst_flip(SurfaceMesh::edge(h))) return true;
        for (int v : corners)
            if (relocate(v, Objective::Quality)) return true;
        return false;
    }
    //! Flips e when that raises the smallest quality of its two faces (see lift_worst()).
    bool worst_flip(int e) {
        if (!flippable(e)) return false;
        const FlipCandidate c = flip_candidate(e);
        return min_quality(c.tris, face_quality(c.faces)) >= face_min_quality(c.faces) + kMinQualityGain &&
               flip_within_error(e, c);
    }

    // ---- basic queries ----------------------------------------------------------------------
    //! What every decision ranks by: the smallest angle, lowered below theta by as much as the
    //! largest angle exceeds max_angle (so a wide triangle is bad, after the narrow ones).
    double score(const Vec3& a, const Vec3& b, const Vec3& c) const {
        const AngleRange r = triangle_angle_range(a, b, c);
        return r.max > max_angle_ ? std::min(r.min, theta_ - (r.max - max_angle_)) : r.min;
    }
    double face_angle(int f) const {
        const auto t = m_.face_vertices(f);
        return score(m_.position(t[0]), m_.position(t[1]), m_.position(t[2]));
    }
    void push(int f) {
        const double a = face_angle(f);
        if (a < theta_) queue_.emplace(a, f);
    }
    void push_around(int v) {
        if (!m_.is_deleted_vertex(v)) m_.for_each_face_of_vertex(v, [&](int f) { push(f); });
    }
    bool constrained(int e) const { return m_.is_border_edge(e) || m_.is_feature(e); }
    Freedom freedom(int v) const {
        if (m_.is_locked(v)) return Freedom::Fixed;
        int n = 0;
        m_.for_each_outgoing(v, [&](int h) { n += constrained(SurfaceMesh::edge(h)); });
        return n == 0 ? Freedom::Free : n == 2 ? Freedom::Slide : Freedom::Fixed;
    }
    bool is_tabu(int v) const { return std::find(tabu_.begin(), tabu_.end(), v) != tabu_.end(); }
    //! \p hint_sq: a guess of the squared distance, for the search (0: none).
    Vec3 project(const Vec3& q, double hint_sq = 0) const {
        return (hint_sq > 0 ? ref_.closest_point(q, hint_sq) : ref_.closest_point(q)).point;
    }
    //! Whether q lies within the current bound of the reference.
    bool near_reference(const Vec3& q) const { return ref_.within(q, limit_sq_); }

    //! Smallest angle over faces; +inf for none.
    template <class Faces_>
    double min_face_angle(const Faces_& faces) const {
        double a = std::numeric_limits<double>::infinity();
        for (int f : faces) a = std::min(a, face_angle(f));
        return a;
    }
    //! Smallest angle of candidate triangles, or -1 when one turns over or degenerates. Stops at
    //! the first triangle below \p floor (most candidates fail: the rest need not be scored).
    double candidate_angle(const std::vector<Tri>& tris,
                           double floor = -std::numeric_limits<double>::infinity()) const {
        double a = std::numeric_limits<double>::infinity();
        for (const Tri& t : tris) {
            const Vec3 n = (t.b - t.a).cross(t.c - t.a);
            const double len = n.norm();
            if (!(len > 0)) return -1;
            if (t.normal_ref.squaredNorm() > 0 && n.dot(t.normal_ref) < kFoldCos * len) return -1;
            a = std::min(a, score(t.a, t.b, t.c));
            if (a < floor) return a;
        }
        return a;
    }
    //! Forward: centroids and edge midpoints of the new triangles (unless !sample_new) and the
    //! moved points lie within max_error of the reference. Backward: the reference samples riding
    //! on the replaced faces lie within max_error of the new triangles.
    template <class Faces_>
    bool within_error(const std::vector<Tri>& tris, const std::vector<Vec3>& moved,
                      const Faces_& old_faces, bool sample_new = true) const {
        for (const Vec3& p : moved)
            if (!near_reference(p)) return false;
        for (const Tri& t : tris) {
            if (!sample_new) break;
            if (!near_reference((t.a + t.b + t.c) / 3) || !near_reference(0.5 * (t.a + t.b)))
                return false;
            if (!t.in_closed_ring && (!near_reference(0.5 * (t.b + t.c)) || !near_reference(0.5 * (t.c + t.a))))
                return false;
        }
        std::vector<int> around;  // filled when first needed
        for (int f : old_faces)
            for (const Sample& s : samples_[f]) {
                double best = std::numeric_limits<double>::infinity();
                Vec3 bary;
                for (const Tri& t : tris)
                    best = std::min(best, (closest_point_on_triangle(s.q, t.a, t.b, t.c, bary) - s.q).squaredNorm());
                const double allowed = std::max(limit_sq_, s.start_sq);
                if (best <= allowed) continue;
                // A sample near the patch's rim may be covered by a face just outside it.
                if (around.empty()) around = surrounding(old_faces);
                if (nearest_face(s.q, around).second > allowed) return false;
            }
        return true;
    }
    //! The faces sharing a vertex with old_faces but not among them; operations leave them as they are.
    template <class Faces_>
    std::vector<int> surrounding(const Faces_& old_faces) const {
        std::vector<int> out;
        for (int f : old_faces)
            for (int v : m_.face_vertices(f))
                m_.for_each_face_of_vertex(v, [&](int g) {
                    if (std::find(std::begin(old_faces), std::end(old_faces), g) == std::end(old_faces)) out.push_back(g);
                });
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
        return out;
    }
    //! The face of `faces` nearest to q and the squared distance (-1, inf for none).
    std::pair<int, double> nearest_face(const Vec3& q, const std::vector<int>& faces) const {
        std::pair<int, double> best = {kInvalid, std::numeric_limits<double>::infinity()};
        Vec3 bary;
        for (int f : faces) {
            const auto t = m_.face_vertices(f);
            const double d = (closest_point_on_triangle(q, m_.position(t[0]), m_.position(t[1]),
                                                        m_.position(t[2]), bary) - q).squaredNorm();
            if (d < best.second) best = {f, d};
        }
        return best;
    }
    //! The samples taken off the faces an operation is about to replace, and the faces around them.
    struct Taken {
        std::vector<Sample> samples;
        std::vector<int> around;
    };
    //! \p moving_within: the operation only moves the faces (a relocation, a flip), so that the
    //! samples stay among them.
    template <class Faces_>
    Taken take_samples(const Faces_& old_faces, bool moving_within = false) {
        Taken taken{{}, moving_within ? std::vector<int>() : surrounding(old_faces)};
        for (int f : old_faces) {
            taken.samples.insert(taken.samples.end(), samples_[f].begin(), samples_[f].end());
            samples_[f].clear();
        }
        return taken;
    }
    //! Hands the samples to the nearest of the faces an operation created and those around them
    //! (after take_samples(..., moving_within): those around only for a sample the new faces
    //! do not cover, i.e. one a face around covers).
    template <class Faces_>
    void give_samples(Taken& taken, const Faces_& new_faces) {
        if (samples_.size() < static_cast<size_t>(m_.faces_size())) samples_.resize(m_.faces_size());
        const bool lazy = taken.around.empty();
        taken.around.insert(taken.around.end(), std::begin(new_faces), std::end(new_faces));
        std::vector<int> all;  // new faces and those around, when first needed
        for (const Sample& s : taken.samples) {
            std::pair<int, double> best = nearest_face(s.q, taken.around);
            if (lazy && best.second > std::max(limit_sq_, s.start_sq)) {
                if (all.empty()) {
                    all = surrounding(new_faces);
                    all.insert(all.end(), std::begin(new_faces), std::end(new_faces));
                }
                best = nearest_face(s.q, all);
            }
            if (best.first != kInvalid) samples_[best.first].push_back(s);
        }
    }
    std::vector<int> faces_of(int v) const {
        std::vector<int> faces;
        m_.for_each_face_of_vertex(v, [&](int f) { faces.push_back(f); });
        return faces;
    }
    Vec3 centroid(int f) const {
        const auto t = m_.face_vertices(f);
        return (m_.position(t[0]) + m_.position(t[1]) + m_.position(t[2])) / 3;
    }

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
            if (constrained(SurfaceMesh::edge(m_.next(g))) || constrained(SurfaceMesh::edge(m_.prev(g))))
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
        const bool along = constrained(e);
        if (!wing_edges_free(h)) return false;
        const int va = m_.from_vertex(h), vb = m_.to_vertex(h);
        const Freedom fa = freedom(va), fb = freedom(vb);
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
            options.push_back({h, fa == Freedom::Free ? project(mid) : mid, true});
        }
        std::vector<int> old_faces;
        std::vector<Tri> tris;
        int best = -1;
        double best_angle = -1;
        for (int i = 0; i < static_cast<int>(options.size()); ++i) {
            const Option& o = options[i];
            collapse_patch(o.h, o.p, old_faces, tris);
            if (tris.empty()) continue;
            const double before = min_face_angle(old_faces), after = candidate_angle(tris);
            if (after < before + kMinGain || after <= best_angle) continue;
            if (!within_error(tris, {o.p}, old_faces)) continue;
            best = i;
            best_angle = after;
        }
        if (best < 0) return false;
        const Option& o = options[best];
        const int kept = m_.to_vertex(o.h);
        collapse_patch(o.h, o.p, old_faces, tris);
        Taken taken = take_samples(old_faces);
        m_.set_position(kept, o.p);
        m_.collapse(o.h);
        give_samples(taken, faces_of(kept));
        ++collapses;
        push_around(kept);
        return true;
    }

    // ---- flip ---------------------------------------------------------------------------------
    bool flippable(int e) const {
        if (constrained(e) || !m_.is_flip_ok(e)) return false;
        const int h = SurfaceMesh::halfedge_of_edge(e, 0);
        return m_.label(m_.face(h)) == m_.label(m_.face(SurfaceMesh::opposite(h)));
    }
    //! The two faces of a flippable e and the two triangles flipping it would make.
    struct FlipCandidate {
        std::array<int, 2> faces;
        std::vector<Tri> tris;
    };
    FlipCandidate flip_candidate(int e) const {
        const int h = SurfaceMesh::halfedge_of_edge(e, 0), o = SurfaceMesh::opposite(h);
        const int f0 = m_.face(h), f1 = m_.face(o);
        const Vec3& u = m_.position(m_.from_vertex(h));
        const Vec3& w = m_.position(m_.to_vertex(h));
        const Vec3& c = m_.position(m_.to_vertex(m_.next(h)));
        const Vec3& d = m_.position(m_.to_vertex(m_.next(o)));
        const Vec3 n = (m_.face_normal(f0) + m_.face_normal(f1)).normalized();
        return {{f0, f1}, {{u, d, c, n}, {d, w, c, n}}};
    }
    //! Flips e when the candidate keeps the error bound (the faces keep their indices).
    bool flip_within_error(int e, const FlipCandidate& c) {
        if (!within_error(c.tris, {}, c.faces)) return false;
        Taken taken = take_samples(c.faces, true);
        m_.flip(e);
        give_samples(taken, c.faces);
        return true;
    }
    //! Flips e when that raises the smallest angle of its two faces.
    bool try_flip(int e) {
        if (!flippable(e)) return false;
        const FlipCandidate c = flip_candidate(e);
        if (candidate_angle(c.tris) < min_face_angle(c.faces) + kMinGain || !flip_within_error(e, c))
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
        if (try_flip(SurfaceMesh::edge(h1)) || try_flip(SurfaceMesh::edge(h2)) ||
            try_flip(SurfaceMesh::edge(h_short)))
            return true;
        std::vector<int> edges;
        m_.for_each_outgoing(m_.to_vertex(m_.next(h_short)), [&](int h) { edges.push_back(SurfaceMesh::edge(h)); });
        for (int e : edges)
            if (try_flip(e)) return true;
        return false;
    }

    // ---- relocation ---------------------------------------------------------------------------
    struct RingFace {
        int f, a, b;  // face (v, a, b), counter-clockwise
        Vec3 normal;  // f's, which its replacements must not turn away from
    };
    //! The faces around a vertex; closed unless the vertex is on the border.
    struct Ring {
        std::vector<RingFace> faces;
        bool closed = false;
    };
    void ring_of(int v, Ring& ring) const {
        ring.faces.clear();
        ring.closed = !m_.is_border_vertex(v);
        m_.for_each_outgoing(v, [&](int h) {
            if (!m_.is_border_halfedge(h))
                ring.faces.push_back({m_.face(h), m_.to_vertex(h), m_.to_vertex(m_.next(h)),
                                      m_.face_normal(m_.face(h))});
        });
    }
    //! The ring's faces with v at p, in \p tris.
    void ring_tris(const Ring& ring, const Vec3& p, std::vector<Tri>& tris) const {
        tris.clear();
        for (const RingFace& r : ring.faces)
            tris.push_back({p, m_.position(r.a), m_.position(r.b), r.normal, ring.closed});
    }
    //! candidate_angle() of ring_tris().
    double ring_angle_at(const Ring& ring, const Vec3& p, std::vector<Tri>& tris,
                         double floor = -std::numeric_limits<double>::infinity()) const {
        ring_tris(ring, p, tris);
        return candidate_angle(tris, floor);
    }
    //! Summed quality of candidate triangles, or -1 when one has an angle outside [theta, max_angle],
    //! turns over or degenerates.
    double good_quality(const std::vector<Tri>& tris) const {
        return candidate_angle(tris, theta_) < theta_ ? -1 : summed_quality(tris);
    }
    static double summed_quality(const std::vector<Tri>& tris) {
        double sum = 0;
        for (const Tri& t : tris) sum += triangle_quality(t.a, t.b, t.c);
        return sum;
    }
    template <class Faces_>
    double face_quality(const Faces_& faces) const {
        double sum = 0;
        for (int f : faces) sum += quality_of(f);
        return sum;
    }
    //! Smallest quality of candidate triangles, or -1 as for good_quality() and when their summed
    //! quality is below \p sum_before (lifting the worst faces must not cost the mean).
    double min_quality(const std::vector<Tri>& tris, double sum_before) const {
        return good_quality(tris) < sum_before ? -1 : smallest_quality(tris);
    }
    static double smallest_quality(const std::vector<Tri>& tris) {
        double q = std::numeric_limits<double>::infinity();
        for (const Tri& t : tris) q = std::min(q, triangle_quality(t.a, t.b, t.c));
        return q;
    }
    template <class Faces_>
    double face_min_quality(const Faces_& faces) const {
        double q = std::numeric_limits<double>::infinity();
        for (int f : faces) q = std::min(q, quality_of(f));
        return q;
    }
    double quality_of(int f) const {
        const auto t = m_.face_vertices(f);
        return triangle_quality(m_.position(t[0]), m_.position(t[1]), m_.position(t[2]));
    }
    //! Flips e when that raises the quality of its two faces (see improve_quality()).
    bool quality_flip(int e) {
        if (!flippable(e)) return false;
        const FlipCandidate c = flip_candidate(e);
        return gains_quality(c.tris, face_quality(c.faces)) && flip_within_error(e, c);
    }
    //! Whether candidate triangles raise the summed quality \p before of the faces they replace.
    bool gains_quality(const std::vector<Tri>& tris, double before) const {
        return good_quality(tris) >= before + kMinQualityGain;
    }
    //! What may_gain() found: v's ring and faces, their quality, and the tangent-plane centre.
    struct GainCheck {
        Ring ring;
        std::vector<int> faces;
        std::vector<Tri> tris;
        double before = 0;  // summed quality
        Vec3 centre;
    };
    //! Whether moving a free v to the centre of its ring in its tangent plane raises the quality
    //! (where that gains nothing, the projected centre gains little: no search is worth it).
    bool may_gain(int v, GainCheck& g) const {
        if (m_.is_deleted_vertex(v) || m_.is_isolated(v) || freedom(v) != Freedom::Free) return false;
        ring_of(v, g.ring);
        g.faces.clear();
        for (const RingFace& r : g.ring.faces) g.faces.push_back(r.f);
        g.before = face_quality(g.faces);
        g.centre = tangent_centre(v);
        ring_tris(g.ring, g.centre, g.tris);
        return gains_quality(g.tris, g.before);
    }
    //! Moves a free v where that raises the quality of its faces (see improve_quality()).
    bool quality_relocate(int v) {
        GainCheck& g = gain_buffer_;
        if (!may_gain(v, g)) return false;
        const std::vector<int>& faces = g.faces;
        std::vector<Tri>& tris = g.tris;
        const Vec3 p = m_.position(v), c = projected_centre(v, g.centre);
        for (int k = 0; k < 2; ++k) {
            const Vec3 q = k == 0 ? c : project(0.5 * (p + c), 0.26 * (c - p).squaredNorm() + limit_sq_);
            ring_tris(g.ring, q, tris);
            if (!gains_quality(tris, g.before) || !within_error(tris, {q}, faces)) continue;
            Taken taken = take_samples(faces, true);
            m_.set_position(v, q);
            give_samples(taken, faces);
            return true;
        }
        return false;
    }
    //! The mean of v's neighbours, moved into v's tangent plane and projected onto the reference;
    //! the mean neighbour distance in \p length.
    Vec3 laplacian_centre(int v, double* length = nullptr) const {
        return projected_centre(v, tangent_centre(v, length));
    }
    //! \p centre (near v) projected onto the reference.
    Vec3 projected_centre(int v, const Vec3& centre) const {
        return project(centre, 1.01 * (centre - m_.position(v)).squaredNorm() + limit_sq_);  // v is on the reference, or near
    }
    //! The mean of v's neighbours moved into v's tangent plane.
    Vec3 tangent_centre(int v, double* length = nullptr) const {
        const Vec3& pv = m_.position(v);
        Vec3 c = Vec3::Zero();
        double sum = 0;
        int n = 0;
        m_.for_each_outgoing(v, [&](int h) {
            const Vec3& w = m_.position(m_.to_vertex(h));
            c += w;
            sum += (w - pv).norm();
            ++n;
        });
        if (length) *length = n > 0 ? sum / n : 0.0;
        if (n == 0) return pv;
        c /= n;
        const Vec3 normal = m_.vertex_normal(v);
        return c - normal.dot(c - pv) * normal;
    }
    //! Candidate positions for v: the paper's Laplacian-centre search for a free vertex, positions
    //! along its two constrained edges for a sliding one.
    void relocation_candidates(int v, Freedom fr, std::vector<Vec3>& out) const {
        out.clear();
        const Vec3& pv = m_.position(v);
        if (fr == Freedom::Slide) {
            m_.for_each_outgoing(v, [&](int h) {
                if (!constrained(SurfaceMesh::edge(h))) return;
                const Vec3& w = m_.position(m_.to_vertex(h));
                for (double s : kSlideSteps) out.push_back(pv + s * (w - pv));
            });
            return;
        }
        if (m_.is_isolated(v)) return;
        double length = 0;
        const Vec3 c = laplacian_centre(v, &length);
        out.push_back(c);
        const Vec3 normal = m_.vertex_normal(v);
        const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
        for (double d : kRelocationSteps)
            for (int k = 0; k < kDirections; ++k) {
                const double phi = 2 * M_PI * k / kDirections;
                out.push_back(project(c + d * length * (std::cos(phi) * t1 + std::sin(phi) * t2),
                                      1.01 * d * d * length * length + limit_sq_));  // c is on it
            }
    }
    //! Moves v to the candidate maximising the objective over its ring, if that rises.
    bool relocate(int v, Objective objective = Objective::Angle) {
        if (m_.is_deleted_vertex(v) || m_.is_isolated(v)) return false;
        const Freedom fr = freedom(v);
        if (fr == Freedom::Fixed) return false;
        Ring ring;
        ring_of(v, ring);
        std::vector<int> faces;
        for (const RingFace& r : ring.faces) faces.push_back(r.f);
        const bool angle = objective == Objective::Angle;
        const double before = angle ? min_face_angle(faces) : face_min_quality(faces);
        const double gain = angle ? kMinGain : kMinQualityGain;
        const double sum_before = angle ? 0 : face_quality(faces);
        std::vector<Vec3> candidates;
        relocation_candidates(v, fr, candidates);
        std::vector<std::pair<double, int>> ranked;
        std::vector<Tri> tris;
        auto value_at = [&](const Vec3& p) {
            if (angle) return ring_angle_at(ring, p, tris, before + gain);
            ring_tris(ring, p, tris);
            return min_quality(tris, sum_before);
        };
        for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
            const double a = value_at(candidates[i]);
            if (a >= before + gain) ranked.emplace_back(a, i);
        }
        std::sort(ranked.begin(), ranked.end(), std::greater<>());
        for (size_t k = 0; k < ranked.size(); ++k) {  // best first; the error check is the costly part
            const Vec3& p = candidates[ranked[k].second];
            ring_tris(ring, p, tris);
            if (!within_error(tris, {p}, faces)) continue;
            Taken taken = take_samples(faces, true);
            m_.set_position(v, p);
            give_samples(taken, faces);
            if (angle) ++relocations, push_around(v);
            return true;
        }
        return false;
    }
    //! Relocates the corners of f, then their neighbours and the corners again.
    bool try_relocations(int f) {
        const auto corners = m_.face_vertices(f);
        bool moved = false;
        for (int v : corners) moved |= relocate(v);
        if (!m_.is_deleted_face(f) && face_angle(f) < theta_) {
            std::vector<int> ring;
            for (int v : corners)
                m_.for_each_outgoing(v, [&](int h) { ring.push_back(m_.to_vertex(h)); });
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
        const int e = SurfaceMesh::edge(h);
        const Vec3& u = m_.position(m_.from_vertex(h));
        const Vec3& w = m_.position(m_.to_vertex(h));
        // Projected also on a border or feature edge: its chord may stray from the reference
        // between the samples checked when it was made, and the projection pulls it back.
        const Vec3 p = project(0.5 * (u + w));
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
        if (candidate_angle(tris) < 0 || !within_error(tris, {p}, old_faces, false)) return false;
        Taken taken = take_samples(old_faces);
        const int x = m_.split(e, p);
        give_samples(taken, faces_of(x));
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

    double fraction_ = 0;  // the progress last reported
    long ticks_ = 0;
    SurfaceMesh& m_;
    const AabbTree& ref_;
    const double theta_, max_angle_, max_error_sq_;
    const double worst_bar_ = isosceles_quality(theta_);  // see lift_worst()
    double limit_sq_ = max_error_sq_;  // the squared bound of the current pass
    GainCheck gain_buffer_;  // reused by quality_relocate()
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue_;
    std::vector<int> visits_;
    std::vector<int> tabu_;
    std::vector<std::vector<Sample>> samples_;  // per face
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

SmallAngleReport remove_small_angles(SurfaceMesh& mesh, const AabbTree& reference,
                                     const SmallAngleOptions& options) {
    if (!(options.min_angle_deg > 0 && options.min_angle_deg < 60))
        throw std::invalid_argument("remove_small_angles: min_angle_deg must be in (0, 60), got " +
                                    std::to_string(options.min_angle_deg));
    if (!(options.max_error >= 0))
        throw std::invalid_argument("remove_small_angles: max_error must be >= 0, got " +
                                    std::to_string(options.max_error));
    if (!(options.max_angle_deg > 60 && options.max_angle_deg <= 180))
        throw std::invalid_argument("remove_small_angles: max_angle_deg must be in (60, 180], got " +
                                    std::to_string(options.max_angle_deg));
    if (options.max_passes < 1)
        throw std::invalid_argument("remove_small_angles: max_passes must be >= 1, got " +
                                    std::to_string(options.max_passes));
    if (options.quality_sweeps < 0 || options.quality_sweeps > 100)
        throw std::invalid_argument("remove_small_angles: quality_sweeps must be in [0, 100], got " +
                                    std::to_string(options.quality_sweeps));
    const auto start = std::chrono::steady_clock::now();
    double max_error = options.max_error;
    // The tree does not expose its box; the mesh approximates the reference, so its box serves.
    if (max_error == 0) max_error = max_error_or_default(max_error, bounding_box_diagonal(mesh.points()));

    SmallAngleReport report;
    const double max_angle = options.max_angle_deg;
    const AngleCount before = count_bad(mesh, options.min_angle_deg, max_angle);
    report.bad_before = before.bad;
    report.wide_before = before.wide;
    report.min_angle_before = before.min_angle;

    if (mesh.has_garbage()) mesh.garbage_collection();
    SmallAngleRemover remover(mesh, reference, options.min_angle_deg, max_angle, max_error,
                              options.reference_points);
    remover.split_budget = 2L * mesh.n_faces() + 100;  // the constant lets a tiny mesh grow; no more
    long budget = 50L * mesh.n_faces() + 1000;  // accepted operations, over all passes
    remover.attempts_left = static_cast<long>(kAttemptsPerFace * mesh.n_faces()) + kAttemptsBase;
    remover.progress_ = options.progress;
    const int bad_start = before.bad + before.wide;
    remover.repair_step = kRepairShare / std::max(bad_start, 1);
    int bad = bad_start;
    while (bad > 0 && report.passes < options.max_passes && budget > 0 && remover.attempts_left > 0) {
        const double fraction = kRepairShare * (1.0 - static_cast<double>(bad) / bad_start);
        report_progress(options.progress, fraction);
        ++report.passes;
        const bool changed = remover.pass(fraction, budget);
        const AngleCount now = count_bad(mesh, options.min_angle_deg, max_angle);
        bad = now.bad + now.wide;
        if (!changed && (bad == 0 || !remover.loosen())) break;
    }
    const auto quality_start = std::chrono::steady_clock::now();
    report.attempts_exhausted = remover.attempts_left <= 0;
    report.quality_moves = remover.improve_quality(options.quality_sweeps);
    report.quality_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - quality_start).count();
    mesh.garbage_collection();
    report_progress(options.progress, 1.0);

    const AngleCount after = count_bad(mesh, options.min_angle_deg, max_angle);
    report.bad_after = after.bad;
    report.wide_after = after.wide;
    report.min_angle_after = after.min_angle;
    report.collapses = remover.collapses;
    report.flips = remover.flips;
    report.splits = remover.splits;
    report.relocations = remover.relocations;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace lwr
