"""Array-level steps of the pipeline (no bpy): thin, timed calls into the native core.

Used by the operators and by ``blender_scripts/remesh.py`` so both run the same sequence.
No geometry is computed here. ``core`` is imported inside the functions, so the add-on registers
(and shows ``core_error()``) when the compiled module is missing.
"""

import dataclasses
import hashlib
import math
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


def digest(*parts):
    """A short hash of arrays (their dtype, shape and bytes) and other values (their repr): the
    key of every cache of results for given inputs."""
    h = hashlib.blake2b(digest_size=16)
    for p in parts:
        if isinstance(p, np.ndarray):
            h.update(str(p.dtype).encode() + str(p.shape).encode())
            h.update(np.ascontiguousarray(p).tobytes())
        else:
            h.update(repr(p).encode())
    return h.hexdigest()


def live_wire(V, F):
    """The LiveWire of (V, F), built once and kept for the next call on the same arrays (Add
    Curve, Trace, Segment and the live-wire tool share it)."""
    from . import core
    key = digest(V, F)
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


def segment(V, F, curves, method="refine", max_error=None, progress=None, sources=False):
    """(V, F, labels) cut along the curves; ``max_error`` as in remesh() (refine keeps a share of
    it: None = the core's default bound, inf = none). The curves are traced with the cached
    LiveWire (the one Add Curve and Trace built). ``progress`` returning False raises
    core.Cancelled. ``sources``: also (face_source, vertex_source), see core.segment."""
    from . import core
    lw = live_wire(V, F)
    traced = [lw.trace(verts, closed=closed) for verts, closed in curve_args(curves)]
    native = None
    if progress is not None:
        if progress(C.SEGMENT_TRACE_SHARE) is False:
            raise core.Cancelled("segment cancelled")

        def native(fraction):
            return progress(C.SEGMENT_TRACE_SHARE + (1 - C.SEGMENT_TRACE_SHARE) * fraction)
    out = core.segment(V, F, traced, method=method, max_error=max_error, return_sources=True,
                       progress=native)
    V2, F2 = as_arrays(out[0], out[1])
    result = (V2, F2, np.ascontiguousarray(out[2], dtype=np.int32))
    if sources:
        result += tuple(np.ascontiguousarray(a, dtype=np.int32) for a in out[3:5])
    return result


def keep_polygons(polygons, F_blender, F, F2, labels, face_source, vertex_source):
    """Polygons of a segmented mesh: each source polygon whose triangles all came through the
    segmentation unchanged (``face_source``) and in one segment is put back as it was (same
    vertices in the same order); the other triangles stay triangles. Index bookkeeping only.

    ``polygons``: the source's {"totals": loops per polygon, "vertices": vertex per loop,
    "tri_to_poly": polygon per loop triangle}; ``F_blender`` its loop triangles as Blender
    made them and ``F`` the ones the core got (after validate's repairs: a repaired triangle is
    not kept); ``F2``, ``labels``, ``face_source``, ``vertex_source``: core.segment's result.
    Returns {"totals", "vertices" (per loop, into the result's vertices), "triangle" (per
    polygon: one of its triangles in F2, for per-face values), "source_polygon" (per polygon,
    -1 for a triangle), "source_loop" (per loop: the source loop it is, -1 for a triangle's
    corner), "corner" (per loop: row 3 t + j of F2's corners, -1 for a kept polygon's loop)}."""
    totals = np.asarray(polygons["totals"], dtype=np.int64)
    tri_to_poly = np.asarray(polygons["tri_to_poly"], dtype=np.int64)
    n_poly, n_tri = len(totals), len(F2)
    out_of_tri = np.full(len(F), -1, dtype=np.int64)
    source = np.asarray(face_source, dtype=np.int64)
    out_of_tri[source[source >= 0]] = np.nonzero(source >= 0)[0]
    same = np.all(np.asarray(F_blender) == np.asarray(F), axis=1)
    good = (out_of_tri >= 0) & same
    label = np.where(good, np.asarray(labels)[np.maximum(out_of_tri, 0)], -1)
    kept = np.bincount(tri_to_poly, weights=~good, minlength=n_poly) == 0
    lo = np.full(n_poly, np.iinfo(np.int64).max)
    hi = np.full(n_poly, np.iinfo(np.int64).min)
    np.minimum.at(lo, tri_to_poly, label)
    np.maximum.at(hi, tri_to_poly, label)
    kept &= (lo == hi)
    # Each output triangle: the kept polygon it belongs to, or -1; a kept polygon takes the
    # place of its first triangle in F2's order.
    poly_of = np.where(source >= 0, tri_to_poly[np.maximum(source, 0)], -1)
    poly_of = np.where((poly_of >= 0) & kept[np.maximum(poly_of, 0)], poly_of, -1)
    first = np.zeros(n_tri, dtype=bool)
    _, first_index = np.unique(poly_of, return_index=True)
    first[first_index] = True
    emit = (poly_of < 0) | first
    triangle = np.nonzero(emit)[0]
    source_polygon = poly_of[triangle]
    out_totals = np.where(source_polygon >= 0, totals[np.maximum(source_polygon, 0)], 3)
    starts = np.concatenate(([0], np.cumsum(totals)[:-1]))
    # Per output loop: its polygon and its place in it.
    owner = np.repeat(np.arange(len(triangle)), out_totals)
    place = np.arange(int(out_totals.sum())) - np.repeat(np.cumsum(out_totals) - out_totals,
                                                         out_totals)
    poly = source_polygon[owner]
    is_kept = poly >= 0
    source_loop = np.where(is_kept, starts[np.maximum(poly, 0)] + place, -1)
    corner = np.where(is_kept, -1, 3 * triangle[owner] + place)
    vs = np.asarray(vertex_source, dtype=np.int64)
    loop_vertices = np.asarray(polygons["vertices"], dtype=np.int64)
    out_vertex = np.full(max(vs.max(initial=-1), loop_vertices.max(initial=-1)) + 1, -1,
                         dtype=np.int64)
    out_vertex[vs[vs >= 0]] = np.nonzero(vs >= 0)[0]
    vertices = np.where(is_kept, out_vertex[loop_vertices[np.maximum(source_loop, 0)]],
                        np.asarray(F2, dtype=np.int64).ravel()[np.maximum(corner, 0)])
    if np.any(vertices < 0):
        raise ValueError("segment: a kept polygon refers to a vertex the result does not have")
    i32 = lambda a: np.ascontiguousarray(a, dtype=np.int32)  # noqa: E731
    return {"totals": i32(out_totals), "vertices": i32(vertices), "triangle": i32(triangle),
            "source_polygon": i32(source_polygon), "source_loop": i32(source_loop),
            "corner": i32(corner)}


def max_error_option(bounded, distance):
    """core.segment_remesh's max_error for the UI's pair: off -> no bound, 0 -> the core's default."""
    if not bounded:
        return float("inf")
    return distance if distance > 0 else None


@dataclasses.dataclass(frozen=True)
class RemeshParams:
    """What a remesh is asked for, as the panel and the batch script set it (angles in degrees;
    None: the core's default; ``max_error`` inf: no bound). ``options()`` makes the core's
    options objects of it."""
    mode: str = "uniform"
    target_edge_length: float = None
    target_vertices: int = None
    tolerance: float = None
    iterations: int = C.DEFAULT_ITERATIONS
    min_angle: float = C.DEFAULT_MIN_ANGLE
    max_angle: float = C.DEFAULT_MAX_ANGLE
    feature_angle: float = C.DEFAULT_CREASE_ANGLE
    max_error: float = None

    def options(self):
        """(core.RemeshOptions, core.SmallAngleOptions) of these parameters (phase 1, phase 2)."""
        from . import core
        bound = 0.0 if self.max_error is None else float(self.max_error)
        phase1 = core.RemeshOptions(
            mode=self.mode, target_edge_length=self.target_edge_length,
            target_vertices=self.target_vertices, tolerance=self.tolerance,
            iterations=self.iterations, feature_angle_deg=self.feature_angle, max_error=bound)
        phase2 = core.SmallAngleOptions(min_angle_deg=self.min_angle, max_angle_deg=self.max_angle,
                                        max_error=bound)
        return phase1, phase2

    def check(self):
        """Raises the core's ValueError (naming the options field and its rule) for the first
        parameter the core refuses, before any work: the core holds the one copy of each rule."""
        for options in self.options():
            options.validate()


def remesh(V, F, labels=None, params=RemeshParams(), progress=None, reference=None):
    """The paper's two phases (RAR per segment, then global small-angle removal) with
    ``params`` (RemeshParams): (V, F, labels, report); report["small_angles"]["bad_after"]
    counts the triangles still below ``params.min_angle`` (and ``wide_after`` those above
    ``params.max_angle``). ``reference`` (V0, F0): the surface the error bound is kept against
    (the input that (V, F) is a segmentation of; None: (V, F) itself). ``progress`` returning
    False raises core.Cancelled."""
    from . import core
    release_live_wire()
    phase1, phase2 = params.options()
    V2, F2, labels2, report = core.segment_remesh(V, F, labels, phase1=phase1, phase2=phase2,
                                                  reference=reference, return_report=True,
                                                  progress=progress)
    V2, F2 = as_arrays(V2, F2)
    return V2, F2, np.ascontiguousarray(labels2, dtype=np.int32), report


@dataclasses.dataclass
class RemeshResult:
    """What remesh_job() made and measured: the segmented mesh (Vs, Fs, labels_s: the input
    when there were no curves), the remesh (V, F, labels, report: core.segment_remesh's), its
    bad faces (small_angle, wide_angle: int32 per face), its degenerate faces, the quality of
    input, segmentation (None without curves) and result, the Hausdorff distance in percent of
    the input's diagonal and the bound check (bound_check())."""
    Vs: np.ndarray
    Fs: np.ndarray
    labels_s: np.ndarray
    V: np.ndarray
    F: np.ndarray
    labels: np.ndarray
    report: dict
    small_angle: np.ndarray
    wide_angle: np.ndarray
    degenerate_faces: int
    q_in: dict
    q_seg: dict
    q_out: dict
    hausdorff: float
    bound: dict

    @property
    def bad_angles(self):
        return bad_angles(self.report)

    @property
    def wide_angles(self):
        return wide_angles(self.report)


def without_loose_vertices(V, F, curves=()):
    """(V, F, curves) without the vertices no face uses, F and the curves' control vertices
    renumbered. A remesh is of the surface; a loose vertex would also widen the bounding box that
    the error bound and the Hausdorff percentage are taken of. ValueError for a control vertex
    that is loose (the core's message)."""
    used = np.zeros(len(V), dtype=bool)
    used[np.asarray(F).ravel()] = True
    if used.all():
        return V, F, curves
    for indices, _closed in curves:
        for v in indices:
            if not used[v]:
                raise ValueError("control vertex %d lies on no face" % v)
    new = np.cumsum(used) - 1
    return (V[used], new[F].astype(F.dtype),
            [([int(new[v]) for v in indices], closed) for indices, closed in curves])


def remesh_job(V, F, labels=None, curves=(), params=RemeshParams(), method="refine",
               stages=None, timer=None):
    """The whole remesh of the operator and of the batch script: segment along ``curves`` (when
    there are any; ``method`` 'refine' or 'cut'), remesh with ``params``, then measure the
    result (bad faces, quality, Hausdorff distance, the bound). ``stages``: a jobs.Stages for
    progress and cancel (None: neither); ``timer``: a Timer that gets the "segment" and "remesh"
    seconds. Returns a RemeshResult; ValueError for what the core refuses."""
    from .jobs import Stages
    stages = stages or Stages(None, None)
    timer = timer or Timer()
    V, F, curves = without_loose_vertices(V, F, curves)
    Vs, Fs, ls, reference = V, F, labels, None
    if curves:
        with timer.stage("segment"):
            Vs, Fs, ls = segment(V, F, curves, method=method, max_error=params.max_error,
                                 progress=stages.step("segmenting", 0.1))
        reference = (V, F)  # the bound is the user's: refine moves vertices off the input
    with timer.stage("remesh"):
        V2, F2, l2, report = remesh(Vs, Fs, ls, params, progress=stages.step("remeshing", 0.85),
                                    reference=reference)
    stages.step("measuring angles", 0.87)
    small, wide = bad_flags(V2, F2, params.min_angle, params.max_angle)
    q_in, q_seg, q_out = quality(V, F), quality(Vs, Fs) if curves else None, quality(V2, F2)
    hausdorff = hausdorff_percent(V, F, V2, F2,
                                  progress=stages.step("measuring the Hausdorff distance", 0.95))
    return RemeshResult(Vs=Vs, Fs=Fs, labels_s=ls, V=V2, F=F2, labels=l2, report=report,
                        small_angle=small, wide_angle=wide,
                        degenerate_faces=int(len(check(V2, F2))), q_in=q_in, q_seg=q_seg,
                        q_out=q_out, hausdorff=hausdorff,
                        bound=bound_check(V, hausdorff, report))


def degrees(radians):
    """Degrees of an angle property: rounded to 1e-4, the float32 storage's precision, so that
    180 degrees stored as float32 radians is 180 again, not just above the core's bound."""
    return round(math.degrees(radians), 4)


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


def hausdorff_percent(V1, F1, V2, F2, progress=None):
    from . import core
    return float(core.hausdorff_percent(V1, F1, V2, F2, progress=progress))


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


def is_cancel(exc):
    """Whether ``exc`` is the core's cancel (progress returned False)."""
    from . import core
    return isinstance(exc, core.Cancelled)


def failure_report(stage, exc):
    """(report level, message) for a native run of ``stage`` that raised ``exc``."""
    if is_cancel(exc):
        return 'INFO', "%s cancelled: nothing was changed" % stage
    return 'ERROR', "%s failed: %s" % (stage, exc)


def ordered_control_vertices(indices, closed):
    """(indices, closed) of a new curve from clicked vertex indices in order: a last index equal
    to the first closes the curve. Raises ValidationError for too few vertices."""
    from .validate import ValidationError
    indices = list(indices)
    if len(indices) >= 3 and indices[-1] == indices[0]:
        indices, closed = indices[:-1], True
    if len(set(indices)) < 2:
        raise ValidationError("Fewer than two vertices in the selection history: click at least "
                              "two vertices, in order, in vertex select mode")
    if closed and len(set(indices)) < 3:
        raise ValidationError("A closed curve needs at least three different vertices")
    return indices, bool(closed)


def carry_materials(poly_mat, V_src, F_src, tri_to_poly, V_new, F_new):
    """Material index per new face from the closest source face (None when not needed)."""
    if poly_mat is None:
        return None
    nearest = closest_faces(V_src, F_src, V_new[F_new].mean(axis=1))
    return poly_mat[tri_to_poly[nearest]]


def carry_corners(corner, V_src, F_src, V_new, F_new):
    """The source's UV maps and colours (convert.read_corner_layers) on the new corners, or None."""
    if corner is None:
        return None
    return transfer_corner_values(V_src, F_src, corner["values"], V_new, F_new)


def check_result(r):
    """Refuse a native result whose per-face arrays do not match its faces, before any change."""
    m = len(r["F"])
    if len(r["F"]) == 0:
        raise ValueError("the native stage returned an empty mesh")
    if r["F"].min() < 0 or r["F"].max() >= len(r["V"]):
        raise ValueError("the native stage returned a face index out of range")
    polygons = len(r["polygons"]["totals"]) if r.get("polygons") is not None else m
    for key, n in (("labels", m), ("small_angle", m), ("materials", polygons)):
        if r.get(key) is not None and len(r[key]) != n:
            raise ValueError("the native stage returned %d %s for %d faces" % (len(r[key]), key, n))


def bad_flags(V, F, min_angle, max_angle):
    """(small, wide): int32 per triangle, 1 below ``min_angle`` / above ``max_angle`` (degrees)."""
    return small_angle_flags(V, F, min_angle), wide_angle_flags(V, F, max_angle)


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
