"""Array-level steps of the pipeline (no bpy): thin, timed calls into the native core.

Used by the operators and by ``blender_scripts/remesh.py`` so both run the same sequence.
No geometry is computed here. ``core`` is imported inside the functions, so the add-on registers
(and shows ``core_error()``) when the compiled module is missing.
"""

import hashlib
import threading
import time

import numpy as np

from . import constants as C


def core_error():
    """None when the native core imports, else its ImportError message (the one check)."""
    try:
        from . import core  # noqa: F401
    except ImportError as exc:
        return str(exc)
    return None


def set_threads(threads):
    """How many threads the core uses from now on, for the whole process (0: every core);
    returns the number it uses."""
    from . import core
    core.set_threads(int(threads))
    return core.threads()


def as_arrays(V, F):
    """The contract's dtypes: V float64 (n, 3), F int32 (m, 3), contiguous."""
    V = np.ascontiguousarray(V, dtype=np.float64).reshape(-1, 3)
    F = np.ascontiguousarray(F, dtype=np.int32).reshape(-1, 3)
    return V, F


def orient(V, F):
    """(F, flipped): F with faces turned to agree with their neighbours (core.orient_faces), the
    repair for imported meshes with mixed normals; F itself when none had to turn. ValueError
    (the core's message) when no orientation exists: a non-manifold edge, a Moebius strip."""
    from . import core
    F2, flipped = core.orient_faces(V, F)
    return (as_arrays(V, F2)[1], int(flipped)) if flipped else (F, 0)


def split_nonmanifold_vertices(V, F):
    """(V2, F2, copies): core.split_nonmanifold_vertices, F2 in the add-on's index type."""
    from . import core
    V2, F2, copies = core.split_nonmanifold_vertices(V, F)
    return as_arrays(V2, F2) + (int(copies),) if copies else (V, F, 0)


def check(V, F):
    """Raise ValueError when (V, F) is not acceptable for the core (its own message); else the
    indices of its degenerate triangles (no area to speak of: valid input, never an output)."""
    if len(V) == 0 or len(F) == 0:
        raise ValueError("the mesh is empty (%d vertices, %d triangles)" % (len(V), len(F)))
    from . import core
    return core.check_mesh(V, F)


def quality(V, F):
    """core.quality as a plain dict of floats/ints."""
    from . import core
    q = core.quality(V, F)
    return {k: (int(q[k]) if k in C.QUALITY_INT_KEYS else float(q[k])) for k, _ in C.QUALITY_KEYS
            if k in q}


def curve_args(curves):
    """[(list of int, bool), ...] from any iterable of (indices, closed)."""
    return [([int(i) for i in verts], bool(closed)) for verts, closed in curves]


# The last LiveWire built, by mesh content: building it costs ~10x a trace, and adding curves one
# after the other traces the same mesh again and again.
_live_wire_cache = {"key": None, "lw": None}
_live_wire_lock = threading.Lock()


def live_wire(V, F):
    from . import core
    h = hashlib.blake2b(digest_size=16)
    h.update(np.ascontiguousarray(V).tobytes())
    h.update(np.ascontiguousarray(F).tobytes())
    key = (V.shape, F.shape, h.digest())
    with _live_wire_lock:
        if _live_wire_cache["key"] != key:
            _live_wire_cache.update(key=None, lw=None)
            _live_wire_cache.update(key=key, lw=core.LiveWire(V, F))
        return _live_wire_cache["lw"]


def release_live_wire():
    """Drops the cached LiveWire (about 250 MB on a million triangles): remesh() does so first,
    so that its peak memory does not hold a live-wire it does not use; the next trace rebuilds it."""
    with _live_wire_lock:
        _live_wire_cache.update(key=None, lw=None)


def trace(V, F, curves):
    """Traced polylines (list of K x 3 float arrays), one per curve."""
    lw = live_wire(V, F)
    return [np.asarray(lw.trace(verts, closed=closed).points, dtype=np.float64)
            for verts, closed in curve_args(curves)]


def segment(V, F, curves, method="refine", max_error=None):
    """(V, F, labels) cut along the curves; ``max_error`` as in remesh() (refine keeps a tenth of
    it: None = the core's default bound, inf = none)."""
    from . import core
    V2, F2, labels = core.segment(V, F, curve_args(curves), method=method, max_error=max_error)
    V2, F2 = as_arrays(V2, F2)
    return V2, F2, np.ascontiguousarray(labels, dtype=np.int32)


def max_error_option(bounded, distance):
    """core.remesh's max_error for the UI's pair: off -> no bound, 0 -> the core's default."""
    if not bounded:
        return float("inf")
    return distance if distance > 0 else None


def remesh(V, F, labels=None, mode="uniform", target_edge_length=None, target_vertices=None,
           tolerance=None, iterations=C.DEFAULT_ITERATIONS, min_angle=C.DEFAULT_MIN_ANGLE,
           max_angle=C.DEFAULT_MAX_ANGLE, feature_angle=C.DEFAULT_CREASE_ANGLE, max_error=None,
           progress=None):
    """The paper's two phases (RAR per segment, then global small-angle removal):
    (V, F, labels, report); report["small_angles"]["bad_after"] counts the triangles still below
    ``min_angle`` (and ``wide_after`` those above ``max_angle``). ``max_error``: None = the
    core's default bound, inf = none. ``progress`` returning False raises core.Cancelled."""
    from . import core
    release_live_wire()
    V2, F2, labels2, report = core.remesh(
        V, F, labels, mode=mode, target_edge_length=target_edge_length,
        target_vertices=target_vertices, tolerance=tolerance, iterations=iterations,
        feature_angle=feature_angle, segment_phase=True, min_angle=min_angle,
        max_angle=max_angle, max_error=max_error, return_report=True, progress=progress)
    V2, F2 = as_arrays(V2, F2)
    return V2, F2, np.ascontiguousarray(labels2, dtype=np.int32), report


def bad_angles(report):
    """Triangles of a remesh result still below the minimum angle (from its report)."""
    return int(report["small_angles"]["bad_after"])


def wide_angles(report):
    """Triangles of a remesh result still above the maximum angle (from its report)."""
    return int(report["small_angles"]["wide_after"])


def small_angle_flags(V, F, min_angle):
    """int32 per face: 1 where the native per-face minimum angle is below ``min_angle``."""
    from . import core
    angles = np.asarray(core.face_min_angles(V, F), dtype=np.float64).ravel()
    return (angles < min_angle).astype(np.int32)


def wide_angle_flags(V, F, max_angle):
    """int32 per face: 1 where the native per-face maximum angle is above ``max_angle``; all 0
    when ``max_angle`` is 180 (no bound)."""
    if max_angle >= 180.0:
        return np.zeros(len(F), dtype=np.int32)
    from . import core
    angles = np.asarray(core.face_max_angles(V, F), dtype=np.float64).ravel()
    return (angles > max_angle).astype(np.int32)


def transfer_corner_values(Vs, Fs, values, V, F):
    """Face-corner values of the source (Vs, Fs) (row 3 t + j: corner j of triangle t) carried
    onto the corners of (V, F) by projection onto the source (UV maps, colours)."""
    from . import core
    return np.asarray(core.transfer_corner_values(Vs, Fs, values, V, F), dtype=np.float64)


def closest_faces(V, F, points):
    from . import core
    return np.asarray(core.closest_faces(V, F, np.ascontiguousarray(points, np.float64)),
                      dtype=np.int32).ravel()


def hausdorff_percent(V1, F1, V2, F2):
    from . import core
    return float(core.hausdorff_percent(V1, F1, V2, F2))


def bound_check(V, hausdorff_pct, report):
    """The remesh's error bound against the distance measured from the input (V, of which
    ``hausdorff_pct`` is the Hausdorff distance in percent of the diagonal) to the result:
    {"max_error", "max_error_percent", "hausdorff", "hausdorff_percent", "met"} (``met`` None
    when there is no bound). The core steers at the bound but cannot always hold it (a coarse
    polyhedron, a fold); this says when it did not."""
    from . import core
    diag = float(core.bounding_box_diagonal(V))
    bound = float(report["max_error"])
    hausdorff = hausdorff_pct * diag / 100.0
    finite = np.isfinite(bound)
    return {"max_error": bound if finite else None,
            "max_error_percent": 100.0 * bound / diag if finite and diag > 0 else None,
            "hausdorff": hausdorff, "hausdorff_percent": float(hausdorff_pct),
            "met": bool(hausdorff <= bound) if finite else None}


def bound_warning(check):
    """One line naming both figures when the bound was missed, else None."""
    if check.get("met") is not False:
        return None
    return ("Hausdorff distance %.4g (%.4f %% of the diagonal) exceeds the error bound %.4g "
            "(%.4f %%)" % (check["hausdorff"], check["hausdorff_percent"], check["max_error"],
                           check["max_error_percent"]))


class Timer:
    """Collects wall-clock seconds per named stage."""

    def __init__(self):
        self.seconds = {}
        self._t0 = time.perf_counter()

    def stage(self, name):
        timer = self

        class _Ctx:
            def __enter__(self):
                self.t = time.perf_counter()

            def __exit__(self, *exc):
                timer.seconds[name] = timer.seconds.get(name, 0.0) + time.perf_counter() - self.t
                return False
        return _Ctx()

    def total(self):
        self.seconds["total"] = time.perf_counter() - self._t0
        return self.seconds
