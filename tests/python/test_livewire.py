import threading

import numpy as np
import pytest

from livewire_remesh import core


def nearest(V, q):
    q = np.asarray(q, float)
    return int(np.argmin(((V - q) ** 2).sum(axis=1)))


def faces_of(F, curve, i):
    """Faces the i-th curve point lies on."""
    v = curve.vertex[i]
    if v >= 0:
        return set(np.nonzero((F == v).any(axis=1))[0])
    a, b = curve.edges[i]
    return set(np.nonzero((F == a).any(axis=1) & (F == b).any(axis=1))[0])


def check_curve(V, F, curve, controls):
    K = len(curve)
    assert curve.points.shape == (K, 3) and curve.points.dtype == np.float64
    assert curve.edges.shape == (K, 2) and curve.vertex.shape == (K,) and curve.t.shape == (K,)
    at_vertex = curve.vertex >= 0
    assert np.all(curve.edges[at_vertex] == -1)
    assert np.allclose(curve.points[at_vertex], V[curve.vertex[at_vertex]])
    e = curve.edges[~at_vertex]
    t = curve.t[~at_vertex][:, None]
    assert np.all(e[:, 0] < e[:, 1]) and np.all((t > 0) & (t < 1))
    assert np.allclose(curve.points[~at_vertex], (1 - t) * V[e[:, 0]] + t * V[e[:, 1]])
    steps = K if curve.closed else K - 1
    for i in range(steps):
        assert faces_of(F, curve, i) & faces_of(F, curve, (i + 1) % K), f"points {i}, {i + 1} share no face"
    assert list(curve.vertex[curve.control_points]) == list(controls)
    closing = [curve.points[0] - curve.points[-1]] if curve.closed else []
    segs = np.diff(curve.points, axis=0)
    assert curve.length == pytest.approx(np.linalg.norm(np.vstack([segs] + closing), axis=1).sum())


def test_isotropic_trace_matches_great_circle():
    V, F = core.icosphere(5)
    lw = core.LiveWire(V, F, metric="isotropic")
    a = nearest(V, [1, 0, 0])
    b = nearest(V, np.array([0.2, 0.6, 0.8]) / np.linalg.norm([0.2, 0.6, 0.8]))
    c = lw.trace([a, b])
    check_curve(V, F, c, [a, b])
    assert not c.closed
    great_circle = np.arccos(np.clip(V[a] @ V[b], -1, 1))
    assert c.length == pytest.approx(great_circle, rel=0.01)


def test_anisotropic_follows_box_crease():
    V, F = core.box(8)
    lw = core.LiveWire(V, F)
    a, b = nearest(V, [-0.75, -1, 1]), nearest(V, [0.75, -1, 1])
    c = lw.trace(np.array([a, b]))
    check_curve(V, F, c, [a, b])
    # On the crease y = -1, z = 1.
    assert np.abs(c.points[:, 1] + 1).max() < 1e-3 and np.abs(c.points[:, 2] - 1).max() < 1e-3


def test_closed_curve_and_seed_path_to():
    V, F = core.torus(2.0, 0.7, 40, 20)
    lw = core.LiveWire(V, F, steiner_points=2)
    controls = [nearest(V, [2.7, 0, 0]), nearest(V, [0, 2.7, 0]), nearest(V, [-2.7, 0, 0])]
    c = lw.trace(controls, closed=True)
    assert c.closed
    check_curve(V, F, c, controls)
    assert c.vertex[-1] != controls[0]
    assert lw.seed_vertex == -1
    lw.seed(controls[0])
    p = lw.path_to(controls[1])
    check_curve(V, F, p, controls[:2])
    assert p.length == pytest.approx(lw.trace(controls[:2]).length)


def test_errors_are_value_errors():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]], float)
    F = np.array([[0, 1, 2], [3, 4, 5]])
    lw = core.LiveWire(V, F)
    with pytest.raises(ValueError, match="at least two"):
        lw.trace([0])
    with pytest.raises(ValueError, match="out of range"):
        lw.trace([0, 6])
    with pytest.raises(ValueError, match="both vertex 1"):
        lw.trace([0, 1, 1])
    with pytest.raises(ValueError, match="control vertices 0 and 3 lie in different parts of the mesh"):
        lw.trace([0, 3])
    with pytest.raises(ValueError, match="at least 3 distinct"):
        lw.trace([0, 1], closed=True)
    with pytest.raises(ValueError, match="no seed"):
        lw.path_to(1)
    with pytest.raises(ValueError, match="metric"):
        core.LiveWire(V, F, metric="euclid")
    with pytest.raises(ValueError, match="steiner_points"):
        core.LiveWire(V, F, steiner_points=-2)
    with pytest.raises(ValueError):
        core.LiveWire(V, F[:0])


def test_seed_while_reading_from_another_thread():
    V, F = core.icosphere(3)
    lw = core.LiveWire(V, F)
    lw.seed(0)
    errors = []

    def read():
        try:
            for w in range(1, len(V), 7):
                assert lw.path_to(w).vertex[-1] == w
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    t = threading.Thread(target=read)
    t.start()
    for v in (5, 9, 13):
        lw.seed(v)
    t.join()
    assert not errors


def test_path_to_during_seed_is_none_or_the_final_path():
    V, F = core.icosphere(5)
    lw = core.LiveWire(V, F)
    targets = list(range(1, len(V), 301))
    early, errors = {}, []
    seeding = threading.Event()
    seeding.set()

    def read():
        try:
            while lw.seed_vertex != 3:
                pass
            while seeding.is_set():
                for w in targets:
                    c = lw.path_to(w, wait=False)
                    if c is not None and seeding.is_set():
                        early.setdefault(w, c)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    t = threading.Thread(target=read)
    t.start()
    lw.seed(3)
    seeding.clear()
    t.join()
    assert not errors
    for w, c in early.items():
        assert np.array_equal(c.points, lw.path_to(w).points)
    for w in targets:
        assert lw.path_to(w, wait=False) is not None
