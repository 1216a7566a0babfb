#include "remeshing/quality_optimization.h"

#include "measures/triangle_quality.h"
#include "mesh/parallel.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

namespace lwr {

namespace {

// Rounds of the worst-first pass over the faces below its bar.
constexpr int kWorstRounds = 3;
// lift_minimum()'s search: the first step (a fraction of the mean neighbour distance), the
// smallest, and the directions tried in the tangent plane.
constexpr double kSearchFirstStep = 1.0 / 4, kSearchLastStep = 1.0 / 256;
constexpr int kSearchDirections = 8;
// polish()'s steps: the sweeps left the vertex near the ring's centre.
constexpr double kPolishFirstStep = 1.0 / 32, kPolishLastStep = 1.0 / 128;
constexpr int kPolishDirections = 6;
// The fractions of a constrained edge polish() may move a sliding vertex along it.
constexpr std::array<double, 5> kPolishSlideSteps = {1.0 / 2, 1.0 / 4, 1.0 / 8, 1.0 / 16, 1.0 / 32};
// polish()'s share of the pass's bound: the pass's whole bound lets the polish's many small moves
// raise the distance to the input where the bound's samples do not see (camel adaptive 35:
// Hausdorff 0.186 -> 0.188 %).
constexpr double kPolishFraction = 0.5;
constexpr int kPolishRounds = 2;  // the second from what the first moved
// polish()'s rounds of sweeps from what it moved and polishes of what they moved.
constexpr int kPolishCycles = 1;
// A rise of the smallest angle (degrees) lift_angle() takes as a move.
constexpr double kMinAngleGainDeg = 0.01;
// How far above the smallest angle (degrees) lift_angle() looks for the worst face: its moves
// raise the smallest angle by far less.
constexpr double kAngleLiftSpan = 5;
constexpr double kSearchTolerance = 1e-6;  // a rise of Q below it is no step
// How much of the summed Q of its ring a move of lift_minimum() may give for each unit its
// smallest Q rises, where no move keeps the sum: with 1 the shared meshes' Q_min all rise (with
// 0.75 some stay where they were), and the sweeps after it win the mean back.
constexpr double kMinimumTrade = 1;

//! Quality Q of the isosceles triangle with apex \p theta_deg: as narrow as allowed, otherwise as
//! good as that allows.
double isosceles_quality(double theta_deg) {
    const double t = theta_deg * M_PI / 180;
    return triangle_quality(Vec3(0, 0, 0), Vec3(std::sin(t / 2), std::cos(t / 2), 0),
                            Vec3(-std::sin(t / 2), std::cos(t / 2), 0));
}

class QualityOptimizer {
public:
    QualityOptimizer(LocalEditor& editor, bool skip_unchanged)
        : ed_(editor), m_(editor.mesh()), skip_unchanged_(skip_unchanged) {}

    //! Up to \p sweeps sweeps of flips and relocations (to the projected Laplacian centre, else
    //! halfway there) that raise the summed quality Q of the faces they replace. Returns the
    //! accepted moves.
    int sweep(int sweeps) { return sweep(sweeps, std::vector<char>(m_.vertices_size(), 1)); }
    //! The same, starting from the \p active vertices only.
    //! What any move changed (its vertices and their neighbours) is marked in \p changed.
    int sweep(int sweeps, std::vector<char> active, std::vector<char>* changed = nullptr) {
        int total = 0;
        // After the first sweep only what changed around is tried again.
        std::vector<char> next(m_.vertices_size(), 0);
        auto touch = [&](int v) {
            mark_ring(v, next);
            if (changed) mark_ring(v, *changed);
        };
        const double from = ed_.fraction();  // the sweeps report the rest of the progress
        for (int s = 0; s < sweeps; ++s) {
            ed_.set_fraction(from + (1 - from) * s / sweeps);
            report_progress(ed_.progress(), ed_.fraction());
            int moves = 0;
            for (int e = 0; e < m_.edges_size(); ++e) {
                if (m_.is_deleted_edge(e)) continue;
                const int h = SurfaceMesh::halfedge_of_edge(e, 0);
                const int a = m_.from_vertex(h), b = m_.to_vertex(h);
                if (!active[a] && !active[b]) continue;
                ed_.tick();
                if (summed_flip(e)) ++moves, touch(a), touch(b);
            }
            // Which vertices may gain, judged in parallel before the moves (the moves re-check).
            std::vector<char> may(m_.vertices_size(), 0);
            parallel_for(m_.vertices_size(), [&](int v) {
                thread_local GainCheck g;  // its vectors keep their memory from vertex to vertex
                may[v] = active[v] && may_gain(v, g);
            });
            for (int v = 0; v < m_.vertices_size(); ++v) {
                if (!may[v]) continue;
                ed_.tick();
                if (summed_relocate(v)) ++moves, touch(v);
            }
            total += moves;
            if (moves == 0) break;
            active.swap(next);
            std::fill(next.begin(), next.end(), 0);
        }
        return total;
    }

    //! Summed quality favours the many; Q_min and AR_max are set by a few faces. This lifts the
    //! faces below isosceles_quality(theta), worst first, by flips and relocations that raise the
    //! smallest Q of the faces they replace. Returns the accepted moves.
    int lift_worst() {
        int total = 0;
        // A lift reads the mesh and the error samples within two rings of f's corners, and a move
        // changes them within two rings of what it moved: a face that failed is tried again only
        // when a move since came that near (else it would fail the same way).
        changed_.assign(m_.vertices_size(), 0);
        failed_.assign(m_.faces_size(), 0);
        for (int round = 0; round < kWorstRounds; ++round) {
            changed_.resize(m_.vertices_size(), 0);
            failed_.resize(m_.faces_size(), 0);
            std::vector<std::pair<double, int>> worst;
            for (int f = 0; f < m_.faces_size(); ++f)
                if (!m_.is_deleted_face(f)) {
                    const double q = ed_.face_quality(f);
                    if (q < worst_bar_) worst.emplace_back(q, f);
                }
            std::sort(worst.begin(), worst.end());
            int moves = 0;
            for (const auto& [q, f] : worst) {
                if (m_.is_deleted_face(f) || ed_.face_quality(f) != q) continue;
                const auto corners = m_.face_vertices(f);
                if (skip_unchanged_ && failed_[f] > 0 &&
                    std::max({changed_[corners[0]], changed_[corners[1]], changed_[corners[2]]}) <= failed_[f]) {
                    ++skipped_;
                    continue;
                }
                ed_.tick();
                if (lift_face(f))
                    ++moves;
                else
                    failed_[f] = stamp_;
            }
            total += moves;
            if (moves == 0) break;
        }
        return total;
    }
    //! lift_worst() lifts a face by one vertex only where that keeps the summed Q of its ring, and
    //! an isolated worst face (a corner of valence 4 between two of 7, its ring balanced about it)
    //! rarely has such a move; Q_min is that one face. This lifts the smallest Q of all, worst
    //! first, while it can: a compass search from each corner of the worst face for the position
    //! raising the smallest Q of its ring, its smallest angle not lowered (theta_min stays),
    //! keeping the ring's summed Q where one corner can, else letting it fall by kMinimumTrade
    //! times the rise.
    //! Then summed-Q sweeps from what moved win the sum back, no new face below the Q_min or the
    //! smallest angle reached. Returns the moves of both.
    int lift_minimum(int sweeps) {
        std::vector<char> moved(m_.vertices_size(), 0);
        std::set<std::pair<double, int>> low;  // the faces below the bar, by Q
        std::vector<double> key(m_.faces_size(), -1);
        auto enter = [&](int f) {
            if (key[f] >= 0) low.erase({key[f], f});
            key[f] = -1;
            const double q = ed_.face_quality(f);
            if (q < worst_bar_) low.emplace(key[f] = q, f);
        };
        for (int f = 0; f < m_.faces_size(); ++f)
            if (!m_.is_deleted_face(f)) enter(f);
        int moves = 0;
        // Each move lifts a ring above the smallest Q by kMinQualityGain or more, so the loop ends;
        // a move per face bounds it on any mesh.
        while (!low.empty() && moves < m_.faces_size()) {
            ed_.tick();
            // A lift that costs no sum first, else one that trades; of the corners' lifts the one
            // costing the least.
            Lift lift;
            for (double trade : {0.0, kMinimumTrade}) {
                for (int c : m_.face_vertices(low.begin()->second)) {
                    const Lift l = search_lift(c, trade);
                    if (l.v >= 0 && (lift.v < 0 || l.sum_change > lift.sum_change)) lift = l;
                }
                if (lift.v >= 0) break;
            }
            const int v = lift.v;
            if (v < 0) break;  // each move raises the smallest Q of a ring: this ends
            ed_.move(v, lift.p, ed_.faces_of(v));
            ++moves;
            moved[v] = 1;
            m_.for_each_outgoing(v, [&](int h) { moved[m_.to_vertex(h)] = 1; });
            m_.for_each_face_of_vertex(v, enter);
        }
        if (moves == 0) return 0;
        return moves + held_sweep(sweeps, std::move(moved));
    }
    //! theta_min is set by one face, and the lifts of Q raise it only where that face's Q is the
    //! worst too. This lifts the smallest angle of all while it can: a compass search from each
    //! corner of the face with the smallest angle for the position raising its ring's smallest
    //! angle, neither the ring's smallest Q nor its summed Q lowered, no angle above the mesh's
    //! largest. Returns the moves.
    int lift_angle() {
        const double widest = widest_angle();
        double lowest = INFINITY;
        std::vector<double> key(m_.faces_size(), INFINITY);
        for (int f = 0; f < m_.faces_size(); ++f)
            if (!m_.is_deleted_face(f)) lowest = std::min(lowest, key[f] = ed_.face_score(f));
        // Only the faces within kAngleLiftSpan of the smallest angle can become the worst.
        const double bar = lowest + kAngleLiftSpan;
        std::set<std::pair<double, int>> low;
        for (int f = 0; f < m_.faces_size(); ++f)
            if (key[f] < bar) low.emplace(key[f], f);
        auto enter = [&](int f) {
            if (key[f] < bar) low.erase({key[f], f});
            key[f] = ed_.face_score(f);
            if (key[f] < bar) low.emplace(key[f], f);
        };
        int moves = 0;
        while (!low.empty() && moves < m_.faces_size()) {  // each move raises a ring's smallest angle
            ed_.tick();
            Lift lift;
            for (int c : m_.face_vertices(low.begin()->second)) {
                const Lift l = search_angle(c, widest);
                if (l.v >= 0 && (lift.v < 0 || l.sum_change > lift.sum_change)) lift = l;
            }
            if (lift.v < 0) break;
            ed_.move(lift.v, lift.p, ed_.faces_of(lift.v));
            ++moves;
            m_.for_each_face_of_vertex(lift.v, enter);
        }
        return moves;
    }
    //! Summed-Q sweeps from the \p active vertices that make no face below the mesh's Q_min or
    //! smallest angle as they stand. Returns the moves.
    int held_sweep(int sweeps, std::vector<char> active, std::vector<char>* changed = nullptr) {
        floor_ = 1, angle_floor_ = 180, ceiling_ = widest_angle();
        for (int f = 0; f < m_.faces_size(); ++f)
            if (!m_.is_deleted_face(f)) {
                floor_ = std::min(floor_, ed_.face_quality(f));
                angle_floor_ = std::min(angle_floor_, ed_.face_score(f));
            }
        angle_floor_ = std::max(angle_floor_, ed_.theta());
        const int moves = sweep(sweeps, std::move(active), changed);
        floor_ = 0, angle_floor_ = ed_.theta(), ceiling_ = 180;
        return moves;
    }
    //! The summed-Q sweeps end where no flip and no move to the ring's centre gains; the optimum
    //! of a ring's summed Q is near the centre, not at it. This moves each vertex where a compass
    //! search in its tangent plane (a crease or border vertex: along its constrained edges) raises
    //! its ring's summed Q, lowering neither the ring's smallest Q nor its smallest angle (so no
    //! later move can take theta_min or Q_min down), within kPolishFraction of the pass's bound,
    //! no sample drifting; a second round from what moved. Its moves open moves of their
    //! neighbours: up to kPolishCycles times summed-Q sweeps from what it moved, then a polish of
    //! what they moved. Returns the moves.
    int polish(int sweeps, double fraction) {
        if (sweeps <= 0) return 0;
        ed_.bound().set_drift(0);
        ed_.bound().set_fraction(kPolishFraction * fraction);
        std::vector<char> moved(m_.vertices_size(), 0), swept(m_.vertices_size(), 0);
        int moves = polish_rounds(std::vector<char>(m_.vertices_size(), 1), moved);
        // Its moves open moves to a ring's centre (and flips) that gain: sweeps from what it moved
        // (no face below the mesh's worst shape), then a polish of what they moved.
        for (int cycle = 0; cycle < kPolishCycles; ++cycle) {
            std::fill(swept.begin(), swept.end(), 0);
            const int swept_moves = held_sweep(sweeps, moved, &swept);
            if (swept_moves == 0) break;
            moves += swept_moves + polish_rounds(swept, moved);
        }
        ed_.bound().set_drift(kQualityDrift);  // the pass's own, as remove_small_angles() sets it
        ed_.bound().set_fraction(fraction);
        return moves;
    }
    //! kPolishRounds of polish() from the \p active vertices, the second from what the first
    //! moved; what any round moved (and its neighbours) marked in \p moved. Returns the moves.
    int polish_rounds(std::vector<char> active, std::vector<char>& moved) {
        std::vector<Vec3> target(m_.vertices_size());
        std::vector<char> found(m_.vertices_size(), 0), round_moved(m_.vertices_size(), 0);
        std::fill(moved.begin(), moved.end(), 0);
        int moves = 0;
        for (int round = 0; round < kPolishRounds; ++round) {
            parallel_for(m_.vertices_size(), [&](int v) {
                thread_local LocalEditor::Ring ring;
                thread_local std::vector<Tri> tris;
                found[v] = active[v] && search_sum(v, ring, tris, target[v]);
            });
            std::fill(round_moved.begin(), round_moved.end(), 0);
            int round_moves = 0;
            for (int v = 0; v < m_.vertices_size(); ++v) {
                if (!found[v]) continue;
                ed_.tick();
                if (!polish_move(v, target[v])) continue;
                ++round_moves;
                mark_ring(v, round_moved);
                mark_ring(v, moved);
            }
            moves += round_moves;
            if (round_moves == 0) break;
            active.swap(round_moved);
        }
        return moves;
    }
    //! The faces lift_worst() did not try again.
    int skipped() const { return skipped_; }

private:
    // ---- summed quality ---------------------------------------------------------------------------
    //! Whether candidate triangles raise the summed quality \p before of the faces they replace.
    //! (summed_quality_in_range() with the sum first: it needs no angle, and most candidates fail it.)
    bool gains_quality(const std::vector<Tri>& tris, double before) const {
        return summed_quality(tris) >= before + kMinQualityGain && !(min_quality(tris) < floor_) && in_range(tris) &&
               (ceiling_ >= 180 || no_angle_above(tris, ceiling_));
    }
    //! Whether no triangle of \p tris has an angle above \p widest.
    static bool no_angle_above(const std::vector<Tri>& tris, double widest) {
        for (const Tri& t : tris)
            if (triangle_angle_range(t.a, t.b, t.c).max > widest) return false;
        return true;
    }
    //! The mesh's largest angle.
    double widest_angle() const {
        double widest = 0;
        for (int f = 0; f < m_.faces_size(); ++f)
            if (!m_.is_deleted_face(f)) {
                const auto t = m_.face_vertices(f);
                widest =
                    std::max(widest, triangle_angle_range(m_.position(t[0]), m_.position(t[1]), m_.position(t[2])).max);
            }
        return widest;
    }
    //! Marks v and its neighbours in \p mark.
    void mark_ring(int v, std::vector<char>& mark) const {
        mark[v] = 1;
        m_.for_each_outgoing(v, [&](int h) { mark[m_.to_vertex(h)] = 1; });
    }
    //! Whether no candidate triangle has an angle outside [theta, max_angle], turns over or degenerates.
    bool in_range(const std::vector<Tri>& tris) const { return ed_.candidates_reach(tris, angle_floor_); }
    //! Flips e when that raises the summed quality of its two faces.
    bool summed_flip(int e) {
        if (!ed_.flippable(e)) return false;
        // The sum first, without the candidate's normal: most flips fail it.
        const int h = SurfaceMesh::halfedge_of_edge(e, 0);
        const std::array<int, 2> faces = {m_.face(h), m_.face(SurfaceMesh::opposite(h))};
        if (!(ed_.flipped_quality(e) >= ed_.summed_face_quality(faces) + kMinQualityGain)) return false;
        const LocalEditor::FlipCandidate c = ed_.flip_candidate(e);
        return gains_quality(c.tris, ed_.summed_face_quality(c.faces)) && ed_.flip_within_error(e, c);
    }
    //! What may_gain() found: v's ring and faces, their quality, and the tangent-plane centre.
    struct GainCheck {
        LocalEditor::Ring ring;
        std::vector<int> faces;
        std::vector<Tri> tris;
        double before = 0;  // summed quality
        Vec3 centre;
    };
    //! Whether moving a free v to the centre of its ring in its tangent plane raises the quality
    //! (where that gains nothing, the projected centre gains little: no search is worth it).
    bool may_gain(int v, GainCheck& g) const {
        if (m_.is_deleted_vertex(v) || m_.is_isolated(v) || ed_.freedom(v) != Freedom::Free) return false;
        ed_.ring_of(v, g.ring);
        g.faces.clear();
        for (const LocalEditor::RingFace& r : g.ring.faces) g.faces.push_back(r.f);
        g.before = ed_.summed_face_quality(g.faces);
        g.centre = ed_.tangent_centre(v);
        ed_.ring_tris(g.ring, g.centre, g.tris);
        return gains_quality(g.tris, g.before);
    }
    //! Moves a free v where that raises the summed quality of its faces.
    bool summed_relocate(int v) {
        GainCheck& g = gain_buffer_;
        if (!may_gain(v, g)) return false;
        const std::vector<int>& faces = g.faces;
        std::vector<Tri>& tris = g.tris;
        const Vec3 p = m_.position(v), c = ed_.projected_centre(v, g.centre);
        for (int k = 0; k < 2; ++k) {
            const Vec3 q =
                k == 0 ? c : ed_.bound().project(0.5 * (p + c), 0.26 * (c - p).squaredNorm() + ed_.bound().limit_sq());
            ed_.ring_tris(g.ring, q, tris);
            if (!gains_quality(tris, g.before) || !ed_.bound().within_error(tris, {q}, faces)) continue;
            ed_.move(v, q, faces);
            return true;
        }
        return false;
    }

    // ---- worst first ------------------------------------------------------------------------------
    //! One flip of an edge of f, else one relocation of a corner, that raises the smallest Q.
    bool lift_face(int f) {
        const auto corners = m_.face_vertices(f);
        int h = m_.halfedge_of_face(f);
        for (int k = 0; k < 3; ++k, h = m_.next(h)) {
            const int e = SurfaceMesh::edge(h);
            if (!worst_flip(e)) continue;
            ++stamp_;
            for (int side = 0; side < 2; ++side) {  // the flipped edge's four corners
                const int g = SurfaceMesh::halfedge_of_edge(e, side);
                mark_two_rings(m_.to_vertex(g));
                mark_two_rings(m_.to_vertex(m_.next(g)));
            }
            return true;
        }
        for (int v : corners)
            if (ed_.relocate(v, Objective::Quality)) {
                ++stamp_;
                mark_two_rings(v);
                return true;
            }
        return false;
    }
    //! Smallest Q of v's ring with v at p, or -1 when an angle falls below \p angle_floor or above
    //! the largest, a face turns over, or the summed Q falls below \p sum_floor by more than
    //! \p trade times the rise of the smallest over \p before.
    double traded_quality(const LocalEditor::Ring& ring, const Vec3& p, double angle_floor, double before,
                          double sum_floor, double trade, std::vector<Tri>& tris) const {
        ed_.ring_tris(ring, p, tris);
        if (!ed_.candidates_reach(tris, angle_floor)) return -1;
        const double q = min_quality(tris);
        return summed_quality(tris) < sum_floor - trade * std::max(0.0, q - before) ? -1 : q;
    }
    //! A position of a vertex v that raises the smallest Q of its ring within the error bound, and
    //! the change of the ring's summed Q there (v -1: none).
    struct Lift {
        int v = -1;
        Vec3 p;
        double sum_change = 0;
    };
    //! Where a compass search from a free v's position (the optimum of the smallest Q is near it,
    //! not near the Laplacian centre) raises its ring's traded_quality(), or a part of the way
    //! there when the error bound stops the whole way.
    Lift search_lift(int v, double trade) {
        if (m_.is_deleted_vertex(v) || m_.is_isolated(v) || ed_.freedom(v) != Freedom::Free) return {};
        LocalEditor::Ring& ring = search_ring_;
        ed_.ring_of(v, ring);
        std::vector<int> faces;
        for (const LocalEditor::RingFace& r : ring.faces) faces.push_back(r.f);
        const double before = ed_.min_face_quality(faces), sum_floor = ed_.summed_face_quality(faces);
        const double angle_floor = std::max(ed_.theta(), ed_.min_face_score(faces));
        return compass_search(v, faces, before, kMinQualityGain, sum_floor, [&](const Vec3& q) {
            return traded_quality(ring, q, angle_floor, before, sum_floor, trade, search_tris_);
        });
    }
    //! Where a compass search from a free v's position raises its ring's smallest angle score,
    //! the ring's smallest Q and summed Q not lowered and no angle above \p widest, or a part of
    //! the way there when the error bound stops the whole way.
    Lift search_angle(int v, double widest) {
        if (m_.is_deleted_vertex(v) || m_.is_isolated(v) || ed_.freedom(v) != Freedom::Free) return {};
        LocalEditor::Ring& ring = search_ring_;
        ed_.ring_of(v, ring);
        std::vector<int> faces;
        for (const LocalEditor::RingFace& r : ring.faces) faces.push_back(r.f);
        const double before = ed_.min_face_score(faces), q_floor = ed_.min_face_quality(faces);
        const double sum_floor = ed_.summed_face_quality(faces);
        return compass_search(v, faces, before, kMinAngleGainDeg, sum_floor, [&](const Vec3& q) -> double {
            std::vector<Tri>& tris = search_tris_;
            ed_.ring_tris(ring, q, tris);
            if (min_quality(tris) < q_floor || summed_quality(tris) < sum_floor || !no_angle_above(tris, widest))
                return -INFINITY;
            return ed_.candidate_score(tris);
        });
    }
    //! The compass search of search_lift() and search_angle() in v's tangent plane, on the error
    //! bound's surface: where \p value (which leaves v's ring at its point in search_tris_) rises
    //! by \p gain over \p before, the whole way there or else a half, a quarter or an eighth of
    //! it, within the error bound.
    template <class Value>
    Lift compass_search(int v, const std::vector<int>& faces, double before, double gain, double sum_floor,
                        Value value) {
        double length = 0;
        ed_.tangent_centre(v, &length);
        const Vec3 start = m_.position(v), normal = m_.vertex_normal(v);
        const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
        Vec3 p = start;
        double best = before;
        for (double step = kSearchFirstStep * length; step > kSearchLastStep * length;) {
            Vec3 next = p;
            double top = best;
            for (int k = 0; k < kSearchDirections; ++k) {
                const double phi = 2 * M_PI * k / kSearchDirections;
                const Vec3 q = ed_.bound().project(p + step * (std::cos(phi) * t1 + std::sin(phi) * t2),
                                                   1.01 * step * step + ed_.bound().limit_sq());  // p is on it
                const double a = value(q);
                if (a > top) top = a, next = q;
            }
            if (top > best + kSearchTolerance)
                best = top, p = next;
            else
                step /= 2;
        }
        if (best < before + gain) return {};
        for (int k = 0; k < 4; ++k) {
            const Vec3 q = k == 0 ? p
                                  : ed_.bound().project(start + std::ldexp(1.0, -k) * (p - start),
                                                        (p - start).squaredNorm() + ed_.bound().limit_sq());
            if (value(q) < before + gain || !ed_.bound().within_error(search_tris_, {q}, faces)) continue;
            return {v, q, summed_quality(search_tris_) - sum_floor};
        }
        return {};
    }
    //! Stamps v and the vertices within two rings of it as changed by the current move.
    void mark_two_rings(int v) {
        m_.for_each_outgoing(v, [&](int h) {
            const int u = m_.to_vertex(h);
            m_.for_each_outgoing(u, [&](int g) { changed_[m_.to_vertex(g)] = stamp_; });
        });
        changed_[v] = stamp_;
    }
    //! Flips e when that raises the smallest quality of its two faces (see lift_worst()).
    bool worst_flip(int e) {
        if (!ed_.flippable(e)) return false;
        const LocalEditor::FlipCandidate c = ed_.flip_candidate(e);
        // (min_quality_in_range() with the cheap tests first.)
        return min_quality(c.tris) >= ed_.min_face_quality(c.faces) + kMinQualityGain &&
               !(summed_quality(c.tris) < ed_.summed_face_quality(c.faces)) && in_range(c.tris) &&
               ed_.flip_within_error(e, c);
    }

    //! Whether v's ring meets polish()'s bars with v at p and its summed Q there (-1: not).
    double polish_value(const LocalEditor::Ring& ring, const Vec3& p, double min_q, double min_angle,
                        std::vector<Tri>& tris) const {
        ed_.ring_tris(ring, p, tris);
        if (min_quality(tris) < min_q || !ed_.candidates_reach(tris, min_angle)) return -1;
        return summed_quality(tris);
    }
    //! The bars of v's ring: its smallest Q and smallest angle (not below theta).
    std::pair<double, double> ring_bars(const LocalEditor::Ring& ring) const {
        double q = 1, a = 180;
        for (const LocalEditor::RingFace& r : ring.faces)
            q = std::min(q, ed_.face_quality(r.f)), a = std::min(a, ed_.face_score(r.f));
        return {q, std::max(a, ed_.theta())};
    }
    //! polish()'s search from v (reads the mesh only): where its ring's summed Q rises by
    //! kMinQualityGain or more.
    bool search_sum(int v, LocalEditor::Ring& ring, std::vector<Tri>& tris, Vec3& out) const {
        if (m_.is_deleted_vertex(v) || m_.is_isolated(v)) return false;
        const Freedom freedom = ed_.freedom(v);
        if (freedom == Freedom::Fixed) return false;
        ed_.ring_of(v, ring);
        double before = 0;
        for (const LocalEditor::RingFace& r : ring.faces) before += ed_.face_quality(r.f);
        double min_q = -1, min_angle = 0;  // ring_bars(), once a step is tried
        double length = 0;
        ed_.tangent_centre(v, &length);
        Vec3 normal = Vec3::Zero();  // the faces' mean: the search's plane needs no angle weights
        for (const LocalEditor::RingFace& r : ring.faces) normal += r.normal;
        if (!(normal.norm() > 0)) return false;
        normal.normalize();
        const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
        Vec3 p = m_.position(v);
        double best = before;
        // The sum first, on the ring's corners alone: the bars are checked only where it rises.
        auto sum_at = [&](const Vec3& q) {
            double sum = 0;
            for (const LocalEditor::RingFace& r : ring.faces)
                sum += triangle_quality(q, m_.position(r.a), m_.position(r.b));
            return sum;
        };
        // Takes q for (top, at) when its sum beats top and it meets the ring's bars.
        auto try_at = [&](const Vec3& q, double& top, Vec3& at) {
            const double a = sum_at(q);
            if (!(a > top)) return;
            if (min_q < 0) std::tie(min_q, min_angle) = ring_bars(ring);
            if (polish_value(ring, q, min_q, min_angle, tris) >= 0) top = a, at = q;
        };
        if (freedom == Freedom::Slide) {  // along its constrained edges (they lie on its line)
            const Vec3 start = p;
            m_.for_each_outgoing(v, [&](int h) {
                if (!ed_.constrained(SurfaceMesh::edge(h))) return;
                const Vec3& w = m_.position(m_.to_vertex(h));
                for (double f : kPolishSlideSteps) try_at(start + f * (w - start), best, p);
            });
            if (best < before + kMinQualityGain) return false;
            out = p;
            return true;
        }
        for (double step = kPolishFirstStep * length; step > kPolishLastStep * length;) {
            Vec3 next = p;
            double top = best;
            for (int k = 0; k < kPolishDirections; ++k) {
                const double phi = 2 * M_PI * k / kPolishDirections;
                try_at(p + step * (std::cos(phi) * t1 + std::sin(phi) * t2), top, next);
            }
            if (top > best + kSearchTolerance)
                best = top, p = next;
            else if (best == before)
                return false;  // no first step gains: the optimum is nearer than it, and worth less
            else
                step /= 2;
        }
        if (best < before + kMinQualityGain) return false;
        out = p;
        return true;
    }
    //! Moves v to the reference's point nearest \p p when that still meets polish()'s bars and
    //! gains, within the error bound.
    bool polish_move(int v, const Vec3& p) {
        LocalEditor::Ring& ring = search_ring_;
        ed_.ring_of(v, ring);
        const auto [min_q, min_angle] = ring_bars(ring);
        std::vector<int> faces;
        for (const LocalEditor::RingFace& r : ring.faces) faces.push_back(r.f);
        const double before = ed_.summed_face_quality(faces);
        const Vec3 q = ed_.freedom(v) == Freedom::Slide
                           ? p
                           : ed_.bound().project(p, 1.01 * (p - m_.position(v)).squaredNorm() + ed_.bound().limit_sq());
        std::vector<Tri>& tris = search_tris_;
        if (polish_value(ring, q, min_q, min_angle, tris) < before + kMinQualityGain ||
            !ed_.bound().within_error(tris, {q}, faces))
            return false;
        ed_.move(v, q, faces);
        return true;
    }
    LocalEditor& ed_;
    SurfaceMesh& m_;
    const double worst_bar_ = isosceles_quality(ed_.theta());  // see lift_worst()
    GainCheck gain_buffer_;                                    // reused by summed_relocate()
    LocalEditor::Ring search_ring_;                            // reused by the searches
    std::vector<Tri> search_tris_;
    // No face a move makes may have a Q below floor_ (summed-Q moves) or an angle score below
    // angle_floor_ (see lift_minimum()).
    double floor_ = 0, angle_floor_ = ed_.theta();
    double ceiling_ = 180;  // nor an angle above it (held_sweep())
    // lift_worst(): moves so far, and per vertex the move that last changed its two rings, per
    // face the move count when its lift last failed (0: none).
    const bool skip_unchanged_;
    long stamp_ = 1;
    std::vector<long> changed_, failed_;
    int skipped_ = 0;  // faces not tried again
};

}  // namespace

QualityOptimizationReport optimize_quality(LocalEditor& editor, const QualityOptimizationOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    QualityOptimizationReport report;
    // Quality is not worth the error the repairs may spend: this pass keeps within a fraction of
    // the bound.
    editor.bound().set_fraction(options.error_fraction);
    QualityOptimizer optimizer(editor, options.skip_unchanged);
    report.sweep_moves = optimizer.sweep(options.sweeps);
    if (options.sweeps > 0) {
        report.worst_moves = optimizer.lift_worst();
        report.worst_moves += optimizer.lift_minimum(options.sweeps);
        report.worst_moves += optimizer.lift_angle();
        report.sweep_moves += optimizer.polish(options.sweeps, options.error_fraction);
    }
    report.worst_skipped = optimizer.skipped();
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace lwr
