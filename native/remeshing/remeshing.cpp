#include "remeshing/remeshing.h"
#include "mesh/creases.h"
#include "mesh/parallel.h"
#include "remeshing/remesher.h"
#include "remeshing/sizing.h"
#include "remeshing/small_angle_removal.h"

#include "curvature/curvature.h"

#include "measures/quality.h"
#include "measures/triangle_quality.h"
#include "spatial/aabb_tree.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace lwr {

namespace {

constexpr int kMaxSweeps = 10;  // bound on the split / collapse / flip sweeps of one pass
// Default sizing parameters, as fractions of the bounding-box diagonal.
constexpr double kDefaultTolerance = 0.001, kDefaultMinLength = 0.002, kDefaultMaxLength = 0.05;
// Error control shrinks the sizing field down to this fraction of the base length, with this
// gradation (length change per distance).
constexpr double kMinSizeFactor = 1.0 / 8, kGradation = 0.25;
// A flip's new faces must keep their normals within 60 degrees of the old ones' mean.
constexpr double kFlipNormalCos = 0.5;
// An edge shorter than this fraction of the local length is a needle's short side.
constexpr double kNeedleSlack = 0.1;
// A split pass stops at this many times the vertices the sizing field asks for (a mesh following
// the field has about that many; the error control shrinks the field by at most half a length per
// iteration, and its smallest factor bounds it): where projected midpoints do not shorten the
// edges (a fold across a thin part), each sweep would otherwise quadruple them (CGAL's pipe:
// 4 GB in one pass; bones: 22k vertices to 690k). What the field asks for is the larger of its
// face integral and the splits of the input's edges down to it: a coarse input's first sweeps
// subdivide its long edges (fans of many, long thin faces) before any collapse, and a cap below
// that stops a sweep halfway, leaving the rest of the surface at the input's edges.
constexpr double kSplitHeadroom = 2;

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    Vec3 bary;
    return (closest_point_on_triangle(p, a, b, c, bary) - p).norm();
}

//! A needle's normal is noise: such faces do not make sharp edges.
int mark_constraints(SurfaceMesh& m, double feature_angle_deg) {
    int count = 0;
    for (int e = 0; e < m.edges_size(); ++e) {
        if (m.is_deleted_edge(e)) continue;
        bool c = m.is_feature(e) || m.is_border_edge(e);
        if (!c)
            c = m.label(m.face(2 * e)) != m.label(m.face(2 * e + 1)) ||
                (feature_angle_deg > 0 && is_sharp_edge(m, e, feature_angle_deg));
        m.set_feature(e, c);
        count += c;
    }
    return count;
}

//! Per-vertex max |principal curvature| (the curvature module's one-ring estimate). Vertices
//! that are not Free (borders, constraint lines) get a value smoothed from their neighbours, as
//! in pmp: curvature across a crease or at a border is not meaningful. Two smoothing rounds.
std::vector<double> max_abs_curvature(const SurfaceMesh& m) {
    const int n = m.vertices_size();
    const Eigen::VectorXd raw = max_abs_curvature_one_ring(m);
    std::vector<double> kappa(n, -1.0);
    for (int v = 0; v < n; ++v)
        if (!m.is_deleted_vertex(v) && vertex_freedom(m, v) == Freedom::Free && raw[v] >= 0) kappa[v] = raw[v];
    for (int round = 0; round < 2; ++round) {
        std::vector<double> smoothed(n, -1.0);
        for (int v = 0; v < n; ++v) {
            if (m.is_deleted_vertex(v)) continue;
            double sum = 0;
            int count = 0;
            m.for_each_outgoing(v, [&](int h) {
                const double k = kappa[m.to_vertex(h)];
                if (k >= 0) sum += k, ++count;
            });
            smoothed[v] = count > 0 ? sum / count : kappa[v];
        }
        kappa.swap(smoothed);
    }
    return kappa;
}

//! Dunyach et al.'s edge length for approximation error eps on a sphere of curvature kappa.
double sizing_from_curvature(double kappa, double eps, double lmin, double lmax) {
    double length = lmax;
    if (kappa > 0) {
        const double r = 1.0 / kappa;
        length = eps < r ? std::sqrt(6 * eps * r - 3 * eps * eps) : eps * std::sqrt(3.0);
    }
    return std::clamp(length, lmin, lmax);
}

double surface_area(const SurfaceMesh& m) {
    double a = 0;
    for (int f = 0; f < m.faces_size(); ++f)
        if (!m.is_deleted_face(f)) a += m.face_area(f);
    return a;
}

//! Vertices a mesh of equilateral triangles of edge `length` needs to cover `area`.
double vertices_for_length(double area, double length) { return 2.0 * area / (std::sqrt(3.0) * length * length); }
}  // namespace

Freedom freedom_of(const SurfaceMesh& m, int v, int constrained) {
    if (m.is_locked(v) || m.is_isolated(v)) return Freedom::Fixed;
    return constrained == 0 ? Freedom::Free : constrained == 2 ? Freedom::Slide : Freedom::Fixed;
}

Freedom vertex_freedom(const SurfaceMesh& m, int v) {
    int constrained = 0;
    m.for_each_outgoing(v, [&](int h) { constrained += m.is_feature(SurfaceMesh::edge(h)); });
    return freedom_of(m, v, constrained);
}

void Remesher::setup_sizing(Points V, Faces F, RemeshReport& report) {
    const double diag = bounding_box_diagonal(V);
    if (adaptive_) {
        report.tolerance = opt_.tolerance > 0 ? opt_.tolerance : kDefaultTolerance * diag;
        tolerance_ = report.tolerance;
        report.min_edge_length = opt_.min_edge_length > 0 ? opt_.min_edge_length : kDefaultMinLength * diag;
        report.max_edge_length = opt_.max_edge_length > 0 ? opt_.max_edge_length : kDefaultMaxLength * diag;
        if (report.min_edge_length > report.max_edge_length)
            throw std::invalid_argument("remesh: min_edge_length exceeds the (default) max_edge_length");
        const std::vector<double> kappa = max_abs_curvature(m_);
        std::vector<double> base(kappa.size());
        for (size_t v = 0; v < kappa.size(); ++v)
            base[v] = sizing_from_curvature(kappa[v], report.tolerance, report.min_edge_length, report.max_edge_length);
        if (vertices_for_length(surface_area(m_), report.min_edge_length) > kMaxTargetVertices)
            throw std::invalid_argument("remesh: min_edge_length too small (more than 2e7 vertices)");
        sizing_ = std::make_unique<SizingField>(std::move(V), std::move(F), std::move(base), kMinSizeFactor,
                                                report.min_edge_length, kGradation);
    } else {
        const double length = uniform_length();
        sizing_ =
            std::make_unique<SizingField>(std::move(V), std::move(F), std::vector<double>(m_.vertices_size(), length),
                                          kMinSizeFactor, 0.0, kGradation);
        report.target_edge_length = length;
    }
    report.max_error = resolve_max_error(opt_.max_error, diag);
    max_error_ = report.max_error;
    if (!adaptive_) cap_by_curvature(max_abs_curvature(m_));  // adaptive lengths follow it already
    size_.vector() = sizing_->sizes();                        // the vertices of m_ are those of the input
}

double Remesher::uniform_length() const {
    double length = opt_.target_edge_length;
    if (length == 0 && opt_.target_vertices > 0)
        length = std::sqrt(2.0 * surface_area(m_) / (std::sqrt(3.0) * opt_.target_vertices));
    if (length == 0) length = mean_edge_length(m_);
    if (!(length > 0)) throw std::invalid_argument("remesh: the mesh has no extent");
    if (vertices_for_length(surface_area(m_), length) > kMaxTargetVertices)
        throw std::invalid_argument("remesh: target_edge_length too small (more than 2e7 vertices)");
    return length;
}

void Remesher::project(int v, Freedom freedom, double hint_sq_distance) {
    if (freedom == Freedom::Fixed) return;
    const bool on_line = freedom == Freedom::Slide;
    int& hint_face = (on_line ? line_face_ : surface_face_)[v];
    const AabbTree& tree = on_line ? *lines_ : *surface_;
    ClosestPoint cp = hint_face >= 0 ? tree.closest_point_near(m_.position(v), hint_face)
                                     : tree.closest_point(m_.position(v), hint_sq_distance);
    if (!on_line && !part_surface_.empty() && face_part_[cp.face] != part_[v]) {
        const int part = part_[v];
        const AabbTree& own = *part_surface_[part];
        cp = hint_face >= 0 && face_part_[hint_face] == part
                 ? own.closest_point_near(m_.position(v), part_row_[hint_face])
                 : own.closest_point(m_.position(v), hint_sq_distance);
        cp.face = part_faces_[part][cp.face];
    }
    hint_face = cp.face;
    // A closest point farther than half the local length and than the caller's bound lies on
    // another sheet or another constraint line (thin parts, nearby creases): moving there would
    // fold the mesh. (The bound matters where error control shrank the length below the edges.)
    if (cp.sq_distance > std::max(0.25 * size_[v] * size_[v], hint_sq_distance)) return;
    if (opt_.project) m_.set_position(v, cp.point);
    const Faces& F = on_line ? line_F_ : sizing_->faces();
    const std::vector<double>& s = sizing_->sizes();
    size_[v] = cp.bary[0] * s[F(cp.face, 0)] + cp.bary[1] * s[F(cp.face, 1)] + cp.bary[2] * s[F(cp.face, 2)];
}

void Remesher::split_parts(const Points& V, const Faces& F) {
    const std::vector<int> component = connected_components(m_);
    std::vector<int> index(component.size(), -1);
    int parts = 0;
    for (int f = 0; f < F.rows(); ++f)
        if (index[component[F(f, 0)]] < 0) index[component[F(f, 0)]] = parts++;
    if (parts < 2) return;
    for (int v = 0; v < m_.vertices_size(); ++v) part_[v] = std::max(index[component[v]], 0);
    part_faces_.assign(parts, {});
    part_row_.resize(F.rows());
    face_part_.resize(F.rows());
    for (int f = 0; f < F.rows(); ++f) {
        std::vector<int>& faces = part_faces_[index[component[F(f, 0)]]];
        part_row_[f] = static_cast<int>(faces.size());
        face_part_[f] = index[component[F(f, 0)]];
        faces.push_back(f);
    }
    for (const std::vector<int>& faces : part_faces_) {
        Faces part_F(faces.size(), 3);
        for (size_t i = 0; i < faces.size(); ++i) part_F.row(i) = F.row(faces[i]);
        part_surface_.push_back(std::make_unique<AabbTree>(V, part_F));
    }
}

void Remesher::split_long_edges() {
    // The edge splits count only on a coarse input, whose first sweeps split long input edges: on a
    // dense scan the higher cap only lets needle walls grow further.
    const double field = sizing_->has_coarse_bends(kFeatureCutBounds * max_error_)
                             ? std::max(sizing_->integrated_vertices(), sizing_->integrated_edge_vertices())
                             : sizing_->integrated_vertices();
    const double max_vertices = kSplitHeadroom * field + input_vertices_;
    for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
        bool changed = false;
        const int n_edges = m_.edges_size();
        for (int e = 0; e < n_edges; ++e) {
            tick();
            if (m_.is_deleted_edge(e)) continue;
            const int v0 = m_.to_vertex(2 * e), v1 = m_.to_vertex(2 * e + 1);
            if (!too_long(v0, v1)) continue;
            if (m_.n_vertices() >= max_vertices) {
                vertex_cap_reached_ = true;
                return;
            }
            const bool constrained = m_.is_feature(e);
            const int v = m_.split(e, 0.5 * (m_.position(v0) + m_.position(v1)));
            size_[v] = 0.5 * (size_[v0] + size_[v1]);
            surface_face_[v] = surface_face_[v0] >= 0 ? surface_face_[v0] : surface_face_[v1];
            part_[v] = part_[v0];
            if (constrained) line_face_[v] = line_face_[v0] >= 0 ? line_face_[v0] : line_face_[v1];
            // The endpoints lie on the input (its line for a constrained edge), so the midpoint
            // is within half the length of it.
            project(v, constrained ? Freedom::Slide : Freedom::Free,
                    0.25 * (m_.position(v0) - m_.position(v1)).squaredNorm() * 1.01);
            changed = true;
        }
        if (!changed) break;
    }
}

// The smallest angle of the faces around from_vertex(h) after collapsing h, or -1 when the
// collapse is not allowed (constraints, topology, fold-over, too long edges).
double Remesher::collapse_min_angle(int h) const {
    const int v0 = m_.from_vertex(h), v1 = m_.to_vertex(h);
    const Freedom freedom = vertex_freedom(m_, v0);
    if (freedom == Freedom::Fixed) return -1;
    if (freedom == Freedom::Slide) {
        // Only along the line, and the edges merged away with the faces must be free.
        if (!m_.is_feature(SurfaceMesh::edge(h))) return -1;
        const int o = SurfaceMesh::opposite(h);
        if (!m_.is_border_halfedge(h) && m_.is_feature(SurfaceMesh::edge(m_.prev(h)))) return -1;
        if (!m_.is_border_halfedge(o) && m_.is_feature(SurfaceMesh::edge(m_.next(o)))) return -1;
    }
    // No edge may become too long; one that already was may stay if it grows no longer (a
    // needle's long sides). Nor may it grow when it was too long already, except by the collapse
    // of a needle's short side (under kNeedleSlack of the local length): its ends are nearly one
    // point, so either direction keeps about the same lengths, and refusing any growth refuses
    // one direction per neighbour, both for most needles beside edges the splits have not
    // shortened yet (they piled up there).
    bool long_edge = false;
    const bool needle = (m_.position(v0) - m_.position(v1)).norm() < kNeedleSlack * std::min(size_[v0], size_[v1]);
    m_.for_each_outgoing(v0, [&](int g) {
        const int a = m_.to_vertex(g);
        if (a != v1 && too_long(v1, a) && !(needle && too_long(v0, a)) &&
            (m_.position(v1) - m_.position(a)).norm() > (m_.position(v0) - m_.position(a)).norm())
            long_edge = true;
    });
    if (long_edge || !m_.is_collapse_ok(h) || m_.collapse_folds_over(h)) return -1;
    const Vec3 &p0 = m_.position(v0), &p1 = m_.position(v1);
    double min_angle = 180, deviation = std::numeric_limits<double>::infinity();
    m_.for_each_outgoing(v0, [&](int g) {
        if (m_.is_border_halfedge(g)) return;
        const int a = m_.to_vertex(g), b = m_.to_vertex(m_.next(g));
        if (a == v1 || b == v1) return;
        const Vec3 &pa = m_.position(a), &pb = m_.position(b);
        min_angle = std::min(min_angle, triangle_min_angle(p1, pa, pb));
        deviation = std::min(deviation, point_triangle_distance(p0, p1, pa, pb));
    });
    // The removed vertex must stay close to the new fan (else a tip or ridge is cut off).
    if (std::isfinite(deviation) && deviation > max_deviation(v0, v1)) return -1;
    return min_angle;
}

namespace {

// Smallest angle of the faces around v.
double vertex_min_angle(const SurfaceMesh& m, int v) {
    double min_angle = 180;
    m.for_each_face_of_vertex(v, [&](int f) {
        const auto c = m.face_vertices(f);
        min_angle = std::min(min_angle, triangle_min_angle(m.position(c[0]), m.position(c[1]), m.position(c[2])));
    });
    return min_angle;
}

}  // namespace

void Remesher::collapse_short_edges() {
    // Whether an edge may collapse depends only on the one-rings of its ends: an edge refused
    // at time rejected[e] is refused again while neither end's ring has changed since (changed[v],
    // the time of the last collapse that touched it).
    std::vector<int> changed(m_.vertices_size(), 0), rejected(m_.edges_size(), -1);
    int clock = 0;
    auto refuse = [&](int e) { rejected[e] = clock; };
    for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
        const int collapses = clock;
        for (int e = 0; e < m_.edges_size(); ++e) {
            tick();
            if (m_.is_deleted_edge(e)) continue;
            const int h01 = 2 * e, h10 = 2 * e + 1;
            const int v0 = m_.from_vertex(h01), v1 = m_.to_vertex(h01);
            if (!too_short(v0, v1) || std::max(changed[v0], changed[v1]) <= rejected[e]) continue;
            const double a01 = collapse_min_angle(h01), a10 = collapse_min_angle(h10);
            if (a01 < 0 && a10 < 0) {
                refuse(e);
                continue;
            }
            const bool prefer01 = a01 > a10 || (a01 == a10 && m_.valence(v1) >= m_.valence(v0));
            const int h = prefer01 ? h01 : h10;
            // Never create an angle below the small-angle threshold that was not there already.
            const double best = std::max(a01, a10);
            if (best < kSmallAngleDeg && best < std::min(vertex_min_angle(m_, v0), vertex_min_angle(m_, v1))) {
                refuse(e);
                continue;
            }
            const int kept = m_.to_vertex(h);
            m_.collapse(h);
            // The rings that changed: the kept vertex's and those of the removed one's neighbours.
            changed[kept] = ++clock;
            m_.for_each_outgoing(kept, [&](int g) { changed[m_.to_vertex(g)] = clock; });
        }
        if (clock == collapses) break;
    }
}

void Remesher::flip_edges() {
    std::vector<int> valence(m_.vertices_size(), 0), target(m_.vertices_size(), 6);
    for (int v = 0; v < m_.vertices_size(); ++v) {
        if (m_.is_deleted_vertex(v)) continue;
        valence[v] = m_.valence(v);
        if (m_.is_border_vertex(v)) target[v] = 4;
    }
    auto unit_normal = [](const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a).normalized(); };
    // A flip depends only on its four vertices (valences, positions, c's ring): an edge refused
    // at time rejected[e] is refused again while none of them was in a flip since (changed[v]).
    std::vector<int> changed(m_.vertices_size(), 0), rejected(m_.edges_size(), -1);
    int clock = 0;
    for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
        const int flips = clock;
        for (int e = 0; e < m_.edges_size(); ++e) {
            tick();
            if (m_.is_deleted_edge(e) || m_.is_feature(e) || m_.is_border_edge(e)) continue;
            // Faces (b, a, c) and (a, b, d) become (c, b, d) and (d, a, c).
            const int h0 = 2 * e, h1 = 2 * e + 1;
            const int a = m_.to_vertex(h0), b = m_.to_vertex(h1);
            const int c = m_.to_vertex(m_.next(h0)), d = m_.to_vertex(m_.next(h1));
            if (std::max({changed[a], changed[b], changed[c], changed[d]}) <= rejected[e]) continue;
            rejected[e] = clock;  // until the flip below
            auto dev = [&](int v, int delta) {
                const int x = valence[v] + delta - target[v];
                return x * x;
            };
            const int before = dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
            const int after = dev(a, -1) + dev(b, -1) + dev(c, 1) + dev(d, 1);
            if (after > before || !m_.is_flip_ok(e)) continue;
            const Vec3 &pa = m_.position(a), &pb = m_.position(b), &pc = m_.position(c), &pd = m_.position(d);
            // Equal-valence flips only for non-Delaunay edges (opposite angles above 180 degrees,
            // i.e. cot(angle at c) + cot(angle at d) < 0): the only ones that can raise the angle.
            if (after == before) {
                const Vec3 ca = pa - pc, cb = pb - pc, da = pa - pd, db = pb - pd;
                const double sc = ca.cross(cb).norm(), sd = da.cross(db).norm();
                if (sc <= 0 || sd <= 0 || ca.dot(cb) * sd + da.dot(db) * sc >= 0) continue;
            }
            const double angle_before = std::min(triangle_min_angle(pb, pa, pc), triangle_min_angle(pa, pb, pd));
            const double angle_after = std::min(triangle_min_angle(pc, pb, pd), triangle_min_angle(pd, pa, pc));
            // Valence flips must not create a small angle that was not there; equal-valence
            // flips must improve the smallest angle (Delaunay-like).
            const bool ok = after < before ? angle_after >= std::min(angle_before, kSmallAngleDeg)
                                           : angle_after > angle_before + 1e-9;
            if (!ok) continue;
            // The old edge must stay close to the new faces (flipping across a ridge cuts it).
            const Vec3 mid = 0.5 * (pa + pb);
            if (std::min(point_triangle_distance(mid, pc, pb, pd), point_triangle_distance(mid, pd, pa, pc)) >
                max_deviation(a, b))
                continue;
            const Vec3 mean = unit_normal(pb, pa, pc) + unit_normal(pa, pb, pd);
            if (unit_normal(pc, pb, pd).dot(mean) < kFlipNormalCos * mean.norm() ||
                unit_normal(pd, pa, pc).dot(mean) < kFlipNormalCos * mean.norm())
                continue;
            m_.flip(e);
            --valence[a], --valence[b], ++valence[c], ++valence[d];
            changed[a] = changed[b] = changed[c] = changed[d] = ++clock;
        }
        if (clock == flips) break;
    }
}

// Collecting before smoothing sizes its caches by the live faces (the first splits about double
// the mesh, the collapses take half of it back).
void Remesher::collect_garbage() {
    if (!m_.has_garbage()) return;
    m_.garbage_collection();  // the properties follow the vertices
    m_ = SurfaceMesh(m_);     // a copy without the capacity the splits left behind; handles stay valid
}

RemeshReport Remesher::run() {
    const auto start = std::chrono::steady_clock::now();
    RemeshReport report;
    m_.delete_isolated_vertices();  // a remesh of the surface has no loose vertices
    m_.garbage_collection();        // vertex indices of m_ are now those of the reference arrays
    if (m_.n_faces() == 0) throw std::invalid_argument("remesh: the mesh has no faces");
    adaptive_ = opt_.mode == RemeshOptions::Mode::Adaptive;
    report.input_vertices = m_.n_vertices();
    input_vertices_ = report.input_vertices;
    std::vector<bool> corner(m_.vertices_size(), false);
    for (int v : corner_vertices(m_))  // before mark_constraints flags the sharp edges
        if (!m_.is_locked(v)) {
            corner[v] = true;
            m_.set_locked(v, true);
            ++report.corners;
        }
    report.constrained_edges = mark_constraints(m_, opt_.feature_angle_deg);
    for (int v = 0; v < m_.vertices_size(); ++v)
        if (vertex_freedom(m_, v) == Freedom::Fixed) {
            fixed_inputs_[v] = {v, corner[v]};
            report.fixed_vertices += !m_.is_isolated(v);
        }

    Points V = m_.points();
    Faces F = m_.faces();
    surface_ = std::make_unique<AabbTree>(V, F);
    split_parts(V, F);
    if (report.constrained_edges > 0) {
        line_F_.resize(report.constrained_edges, 3);
        int row = 0;
        for (int e = 0; e < m_.edges_size(); ++e)
            if (m_.is_feature(e)) {
                const int i = m_.to_vertex(2 * e), j = m_.to_vertex(2 * e + 1);
                line_F_.row(row++) << i, j, j;
            }
        lines_ = std::make_unique<AabbTree>(V, line_F_);
    }
    setup_sizing(std::move(V), std::move(F), report);
    find_cones(report.max_error);

    const bool correct_count = steers_count();
    vertex_goal_ = opt_.target_vertices;
    for (int it = 0; it < opt_.iterations; ++it) {
        progress(it, 0);
        split_long_edges();
        progress(it, 1);
        collapse_short_edges();
        progress(it, 2);
        flip_edges();
        collect_garbage();
        progress(it, 3);
        smooth_and_project();
        report.iterations_done = it + 1;
        // The last two iterations settle with the field they have.
        if (it + 2 < opt_.iterations) update_sizing(it, correct_count, report);
    }
    progress(opt_.iterations, 0);
    for (int v = 0; v < m_.vertices_size(); ++v)
        if (fixed_inputs_[v].corner) m_.set_locked(v, false);
    m_.garbage_collection();

    report.target_edge_length = adaptive_ ? mean_edge_length(m_) : sizing_->base().front();
    report.output_vertices = m_.n_vertices();
    report.vertex_cap_reached = vertex_cap_reached_;
    report.vertex_goal = static_cast<int>(std::lround(vertex_goal_));
    report.min_angle = 180;
    for (int f = 0; f < m_.faces_size(); ++f) {
        const auto c = m_.face_vertices(f);
        report.min_angle =
            std::min(report.min_angle, triangle_min_angle(m_.position(c[0]), m_.position(c[1]), m_.position(c[2])));
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

RemeshReport remesh_in_place(SurfaceMesh& mesh, const RemeshOptions& options) {
    validate(options);
    return Remesher(mesh, options).run();
}

RemeshReport remesh(SurfaceMesh& mesh, const RemeshOptions& options) {
    SurfaceMesh work = mesh;  // the input stays untouched when cancelled or on error
    const RemeshReport report = remesh_in_place(work, options);
    mesh = std::move(work);
    return report;
}

}  // namespace lwr
