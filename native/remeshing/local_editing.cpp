#include "remeshing/local_editing.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace lwr {

namespace {

// A triangle an operation creates may turn at most acos(0.5) = 60 degrees from the one it replaces.
constexpr double kFoldCos = 0.5;
// Relocation search around the Laplacian centre: step lengths (fractions of the local edge
// length, the paper's d = 1, 1/2, 1/4, 1/6, ..., eps) and the number of directions.
constexpr std::array<double, 9> kRelocationSteps = {1.0,      1.0 / 2,  1.0 / 4,  1.0 / 6, 1.0 / 8,
                                                    1.0 / 12, 1.0 / 16, 1.0 / 32, 1.0 / 64};
constexpr int kDirections = 8;
// Positions tried along a border / feature edge, as fractions of the edge.
constexpr std::array<double, 6> kSlideSteps = {1.0 / 2, 1.0 / 3, 1.0 / 4, 1.0 / 6, 1.0 / 8, 1.0 / 16};
// Loops report progress (and honour a cancel) every this many steps.
constexpr int kProgressEvery = 64;

}  // namespace

double summed_quality(const std::vector<Tri>& tris) {
    double sum = 0;
    for (const Tri& t : tris) sum += triangle_quality(t.a, t.b, t.c);
    return sum;
}

double min_quality(const std::vector<Tri>& tris) {
    double q = std::numeric_limits<double>::infinity();
    for (const Tri& t : tris) q = std::min(q, triangle_quality(t.a, t.b, t.c));
    return q;
}

LocalEditor::LocalEditor(SurfaceMesh& mesh, const AabbTree& reference, double theta, double max_angle, double max_error,
                         const Points& reference_points, Progress progress)
    : m_(mesh),
      bound_(mesh, reference, max_error, reference_points, progress),  // before progress_ takes it
      theta_(theta),
      max_angle_(max_angle),
      progress_(std::move(progress)) {}

void LocalEditor::tick() {
    if (++ticks_ % kProgressEvery == 0) report_progress(progress_, fraction_);
}

double LocalEditor::min_face_score(FaceList faces) const {
    double a = std::numeric_limits<double>::infinity();
    for (int f : faces) a = std::min(a, face_score(f));
    return a;
}

namespace {

//! Whether a candidate triangle has no area or turns over against its reference normal.
bool degenerate_or_folded(const Tri& t) {
    const Vec3 n = (t.b - t.a).cross(t.c - t.a);
    const double len = n.norm();
    return !(len > 0) || (t.normal_ref.squaredNorm() > 0 && n.dot(t.normal_ref) < kFoldCos * len);
}

}  // namespace

double LocalEditor::candidate_score(const std::vector<Tri>& tris, double floor) const {
    double a = std::numeric_limits<double>::infinity();
    for (const Tri& t : tris) {
        if (degenerate_or_folded(t)) return kInvalidScore;
        a = std::min(a, angle_score(t.a, t.b, t.c));
        if (a < floor) return a;
    }
    return a;
}

bool LocalEditor::candidates_reach(const std::vector<Tri>& tris, double floor) const {
    if (!std::isfinite(floor)) return !(candidate_score(tris, floor) < floor);
    for (const Tri& t : tris)
        if (degenerate_or_folded(t) || below_score(t.a, t.b, t.c, floor)) return false;
    return true;
}

bool LocalEditor::below_score(const Vec3& a, const Vec3& b, const Vec3& c, double floor) const {
    // angle_score() >= floor: the smallest angle at least floor, and the largest at most
    // upper = max(max_angle, theta + max_angle - floor). An angle atan2(A, d) (A twice the area,
    // d the corner's dot product) is above phi when A cos(phi) - d sin(phi) > 0. Where that is
    // further from 0 than a margin far above its rounding, the atan2 in degrees lies on the same
    // side of the floor; else angle_score() decides.
    struct Bounds {
        double floor = std::numeric_limits<double>::quiet_NaN(), theta = 0, max_angle = 0;
        double cos_lo = 0, sin_lo = 0, cos_hi = 0, sin_hi = 0;
        bool usable = false;
    };
    thread_local Bounds k;  // the floors change seldom; the quality pass checks in parallel
    if (!(k.floor == floor && k.theta == theta_ && k.max_angle == max_angle_)) {
        const double upper = std::max(max_angle_, theta_ + max_angle_ - floor);
        k.floor = floor, k.theta = theta_, k.max_angle = max_angle_;
        k.usable = floor >= 1 && floor <= 179 && upper >= 1 && upper <= 179;
        k.cos_lo = std::cos(floor * M_PI / 180), k.sin_lo = std::sin(floor * M_PI / 180);
        k.cos_hi = std::cos(upper * M_PI / 180), k.sin_hi = std::sin(upper * M_PI / 180);
    }
    if (k.usable) {
        const Vec3 ab = b - a, bc = c - b, ca = a - c;
        const double twice_area = ab.cross(ca).norm();
        const auto [lo, hi] = std::minmax({-ab.dot(ca), -bc.dot(ab), -ca.dot(bc)});
        constexpr double kMargin = 1e-9;                                // relative, against rounding near 1e-16
        const double smallest = twice_area * k.cos_lo - hi * k.sin_lo;  // > 0: above the floor
        const double largest = lo * k.sin_hi - twice_area * k.cos_hi;   // > 0: below the upper end
        const double margin_lo = kMargin * (twice_area + std::abs(hi)),
                     margin_hi = kMargin * (twice_area + std::abs(lo));
        if (smallest < -margin_lo || largest < -margin_hi) return true;
        if (smallest > margin_lo && largest > margin_hi) return false;
    }
    return angle_score(a, b, c) < floor;
}

double LocalEditor::face_quality(int f) const {
    const auto t = m_.face_vertices(f);
    return triangle_quality(m_.position(t[0]), m_.position(t[1]), m_.position(t[2]));
}

double LocalEditor::summed_face_quality(FaceList faces) const {
    double sum = 0;
    for (int f : faces) sum += face_quality(f);
    return sum;
}

double LocalEditor::min_face_quality(FaceList faces) const {
    double q = std::numeric_limits<double>::infinity();
    for (int f : faces) q = std::min(q, face_quality(f));
    return q;
}

double LocalEditor::summed_quality_in_range(const std::vector<Tri>& tris) const {
    return candidates_reach(tris, theta_) ? summed_quality(tris) : -1;
}

double LocalEditor::min_quality_in_range(const std::vector<Tri>& tris, double sum_floor) const {
    return summed_quality_in_range(tris) < sum_floor ? -1 : min_quality(tris);
}

Freedom LocalEditor::freedom(int v) const {
    if (m_.is_locked(v)) return Freedom::Fixed;
    int n = 0;
    m_.for_each_outgoing(v, [&](int h) { n += constrained(SurfaceMesh::edge(h)); });
    return n == 0 ? Freedom::Free : n == 2 ? Freedom::Slide : Freedom::Fixed;
}

std::vector<int> LocalEditor::faces_of(int v) const {
    std::vector<int> faces;
    m_.for_each_face_of_vertex(v, [&](int f) { faces.push_back(f); });
    return faces;
}

void LocalEditor::ring_of(int v, Ring& ring) const {
    ring.faces.clear();
    ring.closed = !m_.is_border_vertex(v);
    m_.for_each_outgoing(v, [&](int h) {
        if (!m_.is_border_halfedge(h))
            ring.faces.push_back({m_.face(h), m_.to_vertex(h), m_.to_vertex(m_.next(h)), m_.face_normal(m_.face(h))});
    });
}

void LocalEditor::ring_tris(const Ring& ring, const Vec3& p, std::vector<Tri>& tris) const {
    tris.clear();
    for (const RingFace& r : ring.faces) tris.push_back({p, m_.position(r.a), m_.position(r.b), r.normal, ring.closed});
}

bool LocalEditor::flippable(int e) const {
    if (constrained(e) || !m_.is_flip_ok(e)) return false;
    const int h = SurfaceMesh::halfedge_of_edge(e, 0);
    return m_.label(m_.face(h)) == m_.label(m_.face(SurfaceMesh::opposite(h)));
}

namespace {

//! The corners of a flip of e: its ends u, w and the opposite corners c, d; the flip makes
//! (u, d, c) and (d, w, c).
struct FlipCorners {
    const Vec3 &u, &w, &c, &d;
    FlipCorners(const SurfaceMesh& m, int h, int o)
        : u(m.position(m.from_vertex(h))),
          w(m.position(m.to_vertex(h))),
          c(m.position(m.to_vertex(m.next(h)))),
          d(m.position(m.to_vertex(m.next(o)))) {}
};

}  // namespace

LocalEditor::FlipCandidate LocalEditor::flip_candidate(int e) const {
    const int h = SurfaceMesh::halfedge_of_edge(e, 0), o = SurfaceMesh::opposite(h);
    const int f0 = m_.face(h), f1 = m_.face(o);
    const FlipCorners k(m_, h, o);
    const Vec3 n = (m_.face_normal(f0) + m_.face_normal(f1)).normalized();
    return {{f0, f1}, {{k.u, k.d, k.c, n}, {k.d, k.w, k.c, n}}};
}

double LocalEditor::flipped_quality(int e) const {
    const int h = SurfaceMesh::halfedge_of_edge(e, 0);
    const FlipCorners k(m_, h, SurfaceMesh::opposite(h));
    double sum = 0;  // as summed_quality() adds them
    sum += triangle_quality(k.u, k.d, k.c);
    sum += triangle_quality(k.d, k.w, k.c);
    return sum;
}

bool LocalEditor::flip_within_error(int e, const FlipCandidate& c) {
    if (!bound_.within_error(c.tris, {}, c.faces)) return false;
    ErrorBound::Taken taken = bound_.take_samples(c.faces, true);
    m_.flip(e);
    bound_.give_samples(taken, c.faces);
    return true;
}

Vec3 LocalEditor::tangent_centre(int v, double* length) const {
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

Vec3 LocalEditor::projected_centre(int v, const Vec3& centre) const {
    // v is on the reference, or near
    return bound_.project(centre, 1.01 * (centre - m_.position(v)).squaredNorm() + bound_.limit_sq());
}

void LocalEditor::relocation_candidates(int v, Freedom fr, std::vector<Vec3>& out) const {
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
            out.push_back(bound_.project(c + d * length * (std::cos(phi) * t1 + std::sin(phi) * t2),
                                         1.01 * d * d * length * length + bound_.limit_sq()));  // c is on it
        }
}

bool LocalEditor::relocate(int v, Objective objective) {
    if (m_.is_deleted_vertex(v) || m_.is_isolated(v)) return false;
    const Freedom fr = freedom(v);
    if (fr == Freedom::Fixed) return false;
    Ring ring;
    ring_of(v, ring);
    std::vector<int> faces;
    for (const RingFace& r : ring.faces) faces.push_back(r.f);
    const bool angle = objective == Objective::Angle;
    const double before = angle ? min_face_score(faces) : min_face_quality(faces);
    const double gain = angle ? kMinGain : kMinQualityGain;
    const double sum_before = angle ? 0 : summed_face_quality(faces);
    std::vector<Vec3> candidates;
    relocation_candidates(v, fr, candidates);
    std::vector<std::pair<double, int>> ranked;
    std::vector<Tri> tris;
    auto value_at = [&](const Vec3& p) {
        ring_tris(ring, p, tris);
        return angle ? candidate_score(tris, before + gain) : min_quality_in_range(tris, sum_before);
    };
    for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
        const double a = value_at(candidates[i]);
        if (a >= before + gain) ranked.emplace_back(a, i);
    }
    std::sort(ranked.begin(), ranked.end(), std::greater<>());
    for (size_t k = 0; k < ranked.size(); ++k) {  // best first; the error check is the costly part
        const Vec3& p = candidates[ranked[k].second];
        ring_tris(ring, p, tris);
        if (!bound_.within_error(tris, {p}, faces)) continue;
        move(v, p, faces);
        return true;
    }
    return false;
}

void LocalEditor::move(int v, const Vec3& p, const std::vector<int>& faces) {
    ErrorBound::Taken taken = bound_.take_samples(faces, true);
    m_.set_position(v, p);
    bound_.give_samples(taken, faces);
}

}  // namespace lwr
