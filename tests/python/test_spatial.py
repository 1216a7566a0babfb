"""core.RayCaster: the native first-hit ray query the live-wire tool picks with."""

import threading

import numpy as np
import pytest

from livewire_remesh import core


def brute_force(V, F, o, d):
    """(face, t) of the nearest hit over every triangle (Moeller-Trumbore in numpy), or None."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    e1, e2 = b - a, c - a
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        s = o - a
        u = np.einsum("ij,ij->i", s, p) * inv
        q = np.cross(s, e1)
        v = (q @ d) * inv
        t = np.einsum("ij,ij->i", e2, q) * inv
    ok = (np.abs(det) > 0) & (u >= 0) & (u <= 1) & (v >= 0) & (u + v <= 1) & (t >= 0)
    if not ok.any():
        return None
    k = np.flatnonzero(ok)[np.argmin(t[ok])]
    return int(k), float(t[k])


@pytest.fixture(scope="module")
def sphere():
    V, F = core.icosphere(3)
    return V, F, core.RayCaster(V, F)


def test_first_hit_matches_brute_force(sphere):
    V, F, rc = sphere
    assert rc.face_count == len(F)
    rng = np.random.default_rng(2)
    hits = 0
    for i in range(400):
        o = rng.uniform(-2, 2, 3)
        d = V[F[i % len(F)]].mean(axis=0) - o if i % 2 else rng.normal(size=3)
        got, ref = rc.cast(o, d), brute_force(V, F, o, d)
        assert (got is None) == (ref is None), (o, d)
        if ref is not None:
            hits += 1
            assert got[1] == pytest.approx(ref[1], rel=1e-12)
            # The point hit lies in the plane of the face it names.
            a, b, c = V[F[got[0]]]
            n = np.cross(b - a, c - a)
            assert abs(np.dot(o + got[1] * d - a, n)) < 1e-9 * np.linalg.norm(n)
    assert hits > 150


def test_misses_and_t_max(sphere):
    V, F, rc = sphere
    assert rc.cast((0, 0, 3), (0, 0, 1)) is None
    face, t = rc.cast((0, 0, 3), (0, 0, -2))       # t in units of the direction
    assert t == pytest.approx(1.0, abs=0.01) and 0 <= face < len(F)
    assert rc.cast((0, 0, 3), (0, 0, -1), t_max=1.9) is None
    assert rc.cast((0, 0, 3), (0, 0, -1), t_max=2.1)[0] == face
    # From inside: the far wall.
    assert rc.cast((0, 0, 0), (1, 0, 0))[1] == pytest.approx(1.0, abs=0.02)


def test_matches_mathutils_bvhtree(sphere):
    """Blender's own BVH (where mathutils is there) finds the same faces."""
    mathutils = pytest.importorskip("mathutils")
    from mathutils.bvhtree import BVHTree
    V, F, rc = sphere
    bvh = BVHTree.FromPolygons(V.tolist(), F.tolist(), all_triangles=True)
    rng = np.random.default_rng(4)
    for _ in range(300):
        o = rng.normal(size=3) * 2
        d = -o + rng.normal(size=3) * 0.3
        _, _, face, dist = bvh.ray_cast(mathutils.Vector(o), mathutils.Vector(d).normalized())
        got = rc.cast(mathutils.Vector(o), mathutils.Vector(d))   # mathutils vectors work too
        assert (got is None) == (face is None)
        if got is not None:
            assert got[1] * np.linalg.norm(d) == pytest.approx(dist, abs=1e-5)


def test_bad_input_is_a_value_error(sphere):
    V, F, rc = sphere
    with pytest.raises(ValueError, match="F has no faces"):
        core.RayCaster(V, np.zeros((0, 3), np.int32))
    with pytest.raises(ValueError, match="out of range"):
        core.RayCaster(V, F + len(V))
    bad = V.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="V"):
        core.RayCaster(bad, F)
    with pytest.raises(ValueError, match="origin must be 3 numbers"):
        rc.cast((0, 0), (0, 0, 1))
    with pytest.raises(ValueError, match="origin is not finite"):
        rc.cast((0, 0, np.inf), (0, 0, 1))
    with pytest.raises(ValueError, match="direction must be real"):
        rc.cast((0, 0, 0), ("a", "b", "c"))
    with pytest.raises(ValueError, match="direction is zero"):
        rc.cast((0, 0, 3), (0, 0, 0))
    with pytest.raises(ValueError, match="t_max"):
        rc.cast((0, 0, 3), (0, 0, -1), t_max=-1.0)


def test_the_build_releases_the_gil():
    """The main thread keeps running while another thread builds a big tree: no pause between
    two of its steps comes near the build's time (holding the GIL would make one as long)."""
    import time
    V, F = core.icosphere(7)         # 327680 faces
    out = {}

    def work():
        start = time.perf_counter()
        out["rc"] = core.RayCaster(V, F)
        out["seconds"] = time.perf_counter() - start

    t = threading.Thread(target=work)
    stamps = [time.perf_counter()]
    t.start()
    while t.is_alive():
        stamps.append(time.perf_counter())
    t.join()
    assert out["rc"].cast((0, 0, 3), (0, 0, -1))[1] == pytest.approx(2.0, abs=1e-3)
    longest = float(np.max(np.diff(stamps)))
    assert longest < 0.5 * out["seconds"], (longest, out["seconds"])
