import numpy as np
import pytest

from mesh_paths import shared_mesh
from livewire_remesh import core


def nearest(V, q):
    return int(np.argmin(((V - np.asarray(q, float)) ** 2).sum(axis=1)))


def rotated_sphere(level=3):
    V, F = core.icosphere(level)
    a, b = 0.13, 0.29
    Rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    Ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    return V @ (Rx @ Ry).T, F


def equator_controls(V, n=5):
    return [nearest(V, [np.cos(2 * np.pi * k / n), np.sin(2 * np.pi * k / n), 0]) for k in range(n)]


def check_labels_follow_plane(V, F, labels, margin):
    """Faces clearly above / below z = 0 carry one label each side."""
    z = V[F].mean(axis=1)[:, 2]
    above, below = set(labels[z > margin]), set(labels[z < -margin])
    assert len(above) == 1 and len(below) == 1 and above != below


@pytest.mark.parametrize("method", ["refine", "cut"])
def test_sphere_loop_gives_two_halves(method):
    V, F = rotated_sphere()
    pair = (equator_controls(V), True)
    V2, F2, labels, report = core.segment(V, F, [pair], method=method, return_report=True)
    assert labels.dtype == np.int32 and labels.shape == (len(F2),)
    assert F2.dtype == np.int32 and V2.shape[1] == 3
    assert set(labels) == {0, 1}
    assert report["segments"] == 2 and report["gaps"] == 0
    assert report["added_vertices"] == len(V2) - len(V)
    assert report["seconds"] >= 0
    core.check_mesh(V2, F2)
    # The anisotropic trace wanders from the equator by up to |z| ~ 0.25 on a sphere.
    check_labels_follow_plane(V2, F2, labels, margin=0.35)
    if method == "refine":
        # Within the default bound the surface stays put; without a bound the curve is followed
        # closer and no new small angle is left at it.
        bound = 100 * core.DEFAULT_MAX_ERROR_FRACTION
        assert core.hausdorff_percent(V, F, V2, F2) <= 2.5 * core.REFINE_ERROR_SHARE * bound
        *_, free = core.segment(V, F, [pair], method=method, max_error=float("inf"),
                                return_report=True)
        assert free["small_angle_faces"] == 0 and free["gaps"] == 0


@pytest.mark.parametrize("bad", [-1.0, float("nan")])
def test_segment_rejects_a_bad_error_bound(bad):
    V, F = rotated_sphere()
    with pytest.raises(ValueError, match="max_error must be 0 .the default., positive or infinite"):
        core.segment(V, F, [(equator_controls(V), True)], max_error=bad)


def test_curve_object_dict_and_pair_agree():
    V, F = rotated_sphere()
    controls = equator_controls(V)
    curve = core.LiveWire(V, F).trace(controls, closed=True)
    as_dict = {"vertex": curve.vertex, "edges": curve.edges, "t": curve.t, "closed": True,
               "control_points": curve.control_points}
    results = [core.segment(V, F, [c]) for c in (curve, as_dict, (controls, True))]
    for V2, F2, labels in results[1:]:
        assert np.array_equal(V2, results[0][0])
        assert np.array_equal(F2, results[0][1])
        assert np.array_equal(labels, results[0][2])


def test_no_curves_is_one_segment():
    V, F = core.icosphere(2)
    V2, F2, labels = core.segment(V, F, [])
    assert np.array_equal(V2, V) and np.array_equal(F2, F) and np.all(labels == 0)


def test_refine_changes_less_than_cut():
    V, F = rotated_sphere()
    pair = (equator_controls(V), True)
    q_in = core.quality(V, F)
    out = {m: core.segment(V, F, [pair], method=m) for m in ("refine", "cut")}
    q = {m: core.quality(out[m][0], out[m][1]) for m in out}
    assert len(out["refine"][0]) - len(V) < len(out["cut"][0]) - len(V)
    assert q["refine"]["angle_min"] > q["cut"]["angle_min"]
    assert abs(q["refine"]["q_avg"] - q_in["q_avg"]) < 0.01


def test_bad_input_is_value_error():
    V, F = rotated_sphere(2)
    curve = core.LiveWire(V, F).trace(equator_controls(V), closed=True)
    good = {"vertex": curve.vertex, "edges": curve.edges, "t": curve.t, "closed": True}
    with pytest.raises(ValueError, match="method"):
        core.segment(V, F, [curve], method="slice")
    with pytest.raises(ValueError, match="missing key 't'"):
        core.segment(V, F, [{"vertex": curve.vertex, "edges": curve.edges}])
    inside = int(np.nonzero(curve.vertex < 0)[0][0])
    bad_t = curve.t.copy()
    bad_t[inside] = 1.5
    with pytest.raises(ValueError, match=r"curve 1, point %d: t = 1.5.* outside \(0, 1\)" % inside):
        core.segment(V, F, [good, dict(good, t=bad_t)])
    bad_v = curve.vertex.copy()
    bad_v[0] = len(V) + 3
    with pytest.raises(ValueError, match="does not exist"):
        core.segment(V, F, [dict(good, vertex=bad_v)])
    with pytest.raises(ValueError, match="control_vertices"):
        core.segment(V, F, [([0, len(V)], False)])
    with pytest.raises(ValueError, match="expected"):
        core.segment(V, F, [42])


def test_lion_head_ear():
    V, F = core.read_mesh(shared_mesh("lion-head.off"))
    # Control vertices around the base of the left ear (plane y = 0.40 near x = -0.31, z = 0.11).
    centre, r = np.array([-0.308, 0.40, 0.114]), 0.05
    ring = [centre + r * np.array([np.cos(a), 0, np.sin(a)]) for a in np.linspace(0, 2 * np.pi, 5, endpoint=False)]
    controls = [nearest(V, p) for p in ring]
    q_in = core.quality(V, F)
    V2, F2, labels, report = core.segment(V, F, [(controls, True)], return_report=True)
    q = core.quality(V2, F2)
    assert report["segments"] == 2 and report["gaps"] == 0
    assert report["added_vertices"] <= 0.005 * len(V)
    assert abs(q["q_avg"] - q_in["q_avg"]) < 0.005
    assert abs(q["small_angle_percent"] - q_in["small_angle_percent"]) < 0.5
    assert abs(q["regular_percent"] - q_in["regular_percent"]) < 0.5
    # The ear is the small segment.
    assert min(np.bincount(labels)) < 0.2 * len(F2)


@pytest.mark.parametrize("method", ["refine", "cut"])
def test_segment_reports_progress_and_cancels(method):
    V, F = rotated_sphere(4)
    pair = (equator_controls(V, 8), True)
    seen = []
    core.segment(V, F, [pair], method=method, progress=lambda f: seen.append(f) or True)
    assert seen == sorted(seen) and seen[0] == 0.0 and seen[-1] == 1.0
    assert len(set(seen)) > 5     # the embedding's own steps, not only start and end
    for stop_at in (1, len(seen) // 2):
        calls = []
        with pytest.raises(core.Cancelled):
            core.segment(V, F, [pair], method=method,
                         progress=lambda f: calls.append(f) or len(calls) < stop_at)


@pytest.mark.parametrize("method", ["refine", "cut"])
def test_segment_sources_name_the_unchanged_input(method):
    V, F = rotated_sphere()
    V2, F2, labels, face_source, vertex_source = core.segment(
        V, F, [(equator_controls(V), True)], method=method, return_sources=True)
    assert face_source.shape == (len(F2),) and vertex_source.shape == (len(V2),)
    kept = face_source >= 0
    assert 0.5 * len(F) < kept.sum() < len(F2)
    # an unchanged face is its input triangle: the same vertices at the same places
    corners = vertex_source[F2[kept]]
    assert (corners >= 0).all()
    assert np.array_equal(np.sort(corners, axis=1), np.sort(F[face_source[kept]], axis=1))
    assert np.array_equal(V2[F2[kept]], V[corners])
    assert len(np.unique(face_source[kept])) == kept.sum()
    old = vertex_source[vertex_source >= 0]
    assert len(np.unique(old)) == len(old) and (vertex_source < 0).any()
