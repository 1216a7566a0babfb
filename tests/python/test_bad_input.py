"""Bad input never crashes the native module: every entry point of core either rejects it with a
ValueError (TypeError where pybind11 rejects the Python type) naming what is wrong and where, or
handles it (loose parts), and never modifies the caller's arrays."""

import os

import numpy as np
import pytest

from livewire_remesh import core


def sphere(level=2, shift=(0.0, 0.0, 0.0)):
    V, F = core.icosphere(level)
    return V + np.asarray(shift), F


def two_spheres():
    V1, F1 = sphere(2)
    V2, F2 = sphere(2, (3.0, 0.0, 0.0))
    return np.vstack([V1, V2]), np.vstack([F1, F2 + len(V1)])


def loop_controls(V, centre_index=None, n=4):
    """Control vertices of a loop around the +z pole of a unit-ish sphere (offset by its centre)."""
    c = V.mean(axis=0) if centre_index is None else centre_index
    picks = []
    for k in range(n):
        a = 2 * np.pi * k / n
        target = c + np.array([0.6 * np.cos(a), 0.6 * np.sin(a), 0.8])
        picks.append(int(np.argmin(np.linalg.norm(V - target, axis=1))))
    return picks


V0, F0 = sphere(2)
LW0 = core.LiveWire(V0, F0)
CONTROLS0 = loop_controls(V0)


# Every entry point taking a mesh, as f(V, F). Array-level ones (measures, io, subdivide) accept any
# index-valid triangle soup; the ones that need a manifold mesh reject the rest.
def _write(V, F, tmp=[None]):
    import tempfile

    path = os.path.join(tempfile.gettempdir(), f"lwr_bad_input_{os.getpid()}.off")
    try:
        core.write_mesh(path, V, F)
    finally:
        if os.path.exists(path):
            os.remove(path)


ARRAY_LEVEL = {
    "quality": lambda V, F: core.quality(V, F),
    "face_min_angles": lambda V, F: core.face_min_angles(V, F),
    "face_max_angles": lambda V, F: core.face_max_angles(V, F),
    "hausdorff_percent": lambda V, F: core.hausdorff_percent(V, F, V0, F0),
    "hausdorff_percent_2nd": lambda V, F: core.hausdorff_percent(V0, F0, V, F),
    "closest_faces": lambda V, F: core.closest_faces(V, F, V0[:5]),
    "write_mesh": _write,
    "subdivide": lambda V, F: core.subdivide(V, F),
}
MANIFOLD = {
    "check_mesh": lambda V, F: core.check_mesh(V, F),
    "LiveWire": lambda V, F: core.LiveWire(V, F),
    "segment": lambda V, F: core.segment(V, F, []),
    "remesh": lambda V, F: core.remesh(V, F, iterations=1),
    "remove_small_angles": lambda V, F: core.remove_small_angles(V, F),
}
# The repair takes what an orientation exists for (bowties, mixed normals, no faces at all).
REPAIR = {"orient_faces": lambda V, F: core.orient_faces(V, F)}
ALL = {**ARRAY_LEVEL, **MANIFOLD, **REPAIR}


def call_ok(fn, V, F):
    Vc, Fc = V.copy(), F.copy()
    fn(V, F)
    assert np.array_equal(V, Vc) and np.array_equal(F, Fc), "input modified in place"


# --- conversions: shapes, dtypes, indices, coordinates (all entry points) -------------------------

BAD_ARRAYS = [
    ("index too large", lambda: (V0, np.where(F0 == 7, len(V0), F0)), "out of range"),
    ("negative index", lambda: (V0, np.where(F0 == 7, -1, F0)), "vertex index -1 out of range"),
    # int64 before the where: numpy 2 casts a Python int to the array's int32, wrapping it.
    ("huge int64 index", lambda: (V0, np.where(F0 == 7, 2**62, F0.astype(np.int64))), "out of range"),
    ("index 2**32 (wraps to 0)", lambda: (V0, np.where(F0 == 0, 2**32, F0.astype(np.int64))), "out of range"),
    ("faces (m, 2)", lambda: (V0, F0[:, :2]), "F must be an (n, 3) array, got shape"),
    ("faces 1-D", lambda: (V0, F0.ravel()), "F must be an (n, 3) array, got shape"),
    ("faces 3-D", lambda: (V0, F0.reshape(-1, 3, 1)), "F must be an (n, 3) array, got shape"),
    ("points (n, 2)", lambda: (V0[:, :2], F0), "V must be an (n, 3) array, got shape"),
    ("points 1-D", lambda: (V0.ravel(), F0), "V must be an (n, 3) array, got shape"),
    ("points empty 1-D", lambda: (np.zeros(0), F0), "V must be an (n, 3) array, got shape (0,)"),
    ("float faces", lambda: (V0, F0.astype(float)), "F must be an integer array, got dtype float64"),
    ("bool faces", lambda: (V0, F0 > 3), "F must be an integer array, got dtype bool"),
    ("string faces", lambda: (V0, F0.astype(str)), "F must be an integer array"),
    ("object faces", lambda: (V0, F0.astype(object)), "F must be an integer array, got dtype object"),
    ("faces a string", lambda: (V0, "faces"), "F must be an (n, 3) array"),
    ("faces None", lambda: (V0, None), "F must be an (n, 3) array"),
    ("ragged faces", lambda: (V0, [[0, 1, 2], [0, 1]]), "F is not convertible to an array"),
    ("string points", lambda: (V0.astype(str), F0), "V must be a real array, got dtype"),
    ("object points", lambda: (V0.astype(object), F0), "V must be a real array, got dtype object"),
    ("bool points", lambda: (V0 > 0, F0), "V must be a real array, got dtype bool"),
    ("complex points", lambda: (V0.astype(complex), F0), "V must be a real array"),
    ("NaN coordinate", lambda: (np.where(np.arange(len(V0))[:, None] == 5, np.nan, V0), F0), "V: vertex 5 has a non-finite coordinate"),
    ("huge coordinate", lambda: (np.where(np.arange(len(V0))[:, None] == 3, 1e50, V0), F0), "V: vertex 3 has a coordinate beyond"),
    ("inf coordinate", lambda: (np.where(np.arange(len(V0))[:, None] == 9, np.inf, V0), F0), "V: vertex 9 has a non-finite coordinate"),
]


@pytest.mark.parametrize("entry", sorted(ALL))
@pytest.mark.parametrize("case", BAD_ARRAYS, ids=[c[0] for c in BAD_ARRAYS])
def test_bad_arrays_are_value_errors(entry, case):
    _, make, fragment = case
    V, F = make()
    # hausdorff_percent names its arrays V1, F1 (first mesh) and V2, F2 (second).
    suffix = {"hausdorff_percent": "1", "hausdorff_percent_2nd": "2"}.get(entry, "")
    fragment = fragment.replace("V ", f"V{suffix} ").replace("V:", f"V{suffix}:").replace("F ", f"F{suffix} ")
    before = [np.array(x, copy=True) if isinstance(x, np.ndarray) else x for x in (V, F)]
    with pytest.raises(ValueError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        ALL[entry](V, F)
    for b, x in zip(before, (V, F)):
        if isinstance(x, np.ndarray):
            assert np.array_equal(b, x, equal_nan=x.dtype.kind == "f")


def test_index_error_names_the_face():
    F = F0.copy()
    F[17, 2] = len(V0) + 5
    with pytest.raises(ValueError, match=rf"F\[17\]: vertex index {len(V0) + 5} out of range"):
        core.check_mesh(V0, F)


# --- geometry and topology ---------------------------------------------------------------------

def bowtie():
    """Two fans of a sphere sharing one vertex only: a non-manifold vertex."""
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], float)
    F = np.array([[0, 1, 2], [0, 3, 4]])
    return V, F


def fin():
    """Three faces on one edge: a non-manifold edge."""
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], float)
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    return V, F


def flipped_face():
    F = F0.copy()
    F[3] = F[3, ::-1]
    return V0, F


def duplicate_face():
    return V0, np.vstack([F0, F0[:1]])


def repeated_index():
    F = F0.copy()
    F[4, 1] = F[4, 0]
    return V0, F


def empty():
    return np.zeros((0, 3)), np.zeros((0, 3), np.int32)


def no_faces():
    return V0, np.zeros((0, 3), np.int32)


BAD_TOPOLOGY = [
    ("degenerate face (repeated index)", repeated_index, "face 4.*repeats a vertex"),
    ("duplicate face", duplicate_face, "edge|duplicate"),
    ("non-manifold edge", fin, "edge"),
    ("non-manifold vertex (bowtie)", bowtie, "non-manifold vertex 0"),
    ("inconsistent orientation", flipped_face, "orient|edge"),
    ("empty mesh", empty, "no faces"),
    ("vertices but no faces", no_faces, "no faces"),
]


@pytest.mark.parametrize("entry", sorted(MANIFOLD))
@pytest.mark.parametrize("case", BAD_TOPOLOGY, ids=[c[0] for c in BAD_TOPOLOGY])
def test_bad_topology_is_value_error(entry, case):
    _, make, fragment = case
    V, F = make()
    Vc, Fc = V.copy(), F.copy()
    with pytest.raises(ValueError, match=fragment):
        MANIFOLD[entry](V, F)
    assert np.array_equal(V, Vc) and np.array_equal(F, Fc)


@pytest.mark.parametrize("entry", sorted(ARRAY_LEVEL))
@pytest.mark.parametrize("case", BAD_TOPOLOGY[:5], ids=[c[0] for c in BAD_TOPOLOGY[:5]])
def test_array_level_entries_take_any_index_valid_soup(entry, case):
    _, make, _ = case
    V, F = make()
    call_ok(ARRAY_LEVEL[entry], V, F)


@pytest.mark.parametrize("entry", ["quality", "face_min_angles", "face_max_angles", "subdivide",
                                   "write_mesh"])
def test_array_level_entries_take_empty_meshes(entry):
    V, F = empty()
    call_ok(ARRAY_LEVEL[entry], V, F)


@pytest.mark.parametrize("entry", ["hausdorff_percent", "hausdorff_percent_2nd", "closest_faces"])
@pytest.mark.parametrize("make", [empty, no_faces])
def test_queries_on_empty_meshes_are_value_errors(entry, make):
    V, F = make()
    with pytest.raises(ValueError, match="no faces"):
        ARRAY_LEVEL[entry](V, F)


def test_quality_of_degenerate_triangles_is_finite():
    V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 0, 0]], float)
    F = np.array([[0, 1, 2], [0, 1, 3]])
    q = core.quality(V, F)
    assert not any(np.isnan(v) for v in q.values())
    assert q["angle_min"] == 0 and q["ar_max"] == np.inf  # a degenerate triangle has no aspect ratio
    assert np.all(np.isfinite(core.face_min_angles(V, F)))
    assert np.all(np.isfinite(core.face_max_angles(V, F)))


def test_flat_and_coincident_meshes_do_not_crash_the_pipeline():
    # All vertices in one point: the mesh is topologically valid but has no geometry.
    V = np.zeros_like(V0)
    for fn in MANIFOLD.values():
        try:
            fn(V, F0)
        except ValueError as e:
            assert str(e)


# --- loose parts ----------------------------------------------------------------------------------

def test_loose_parts_are_segmented_and_remeshed_each():
    V, F = two_spheres()
    n1 = len(V0)
    core.check_mesh(V, F)
    c1 = loop_controls(V[:n1])
    c2 = [n1 + c for c in loop_controls(V[n1:] - [3, 0, 0])]
    lw = core.LiveWire(V, F)
    curves = [lw.trace(c1, closed=True), lw.trace(c2, closed=True)]
    V2, F2, labels = core.segment(V, F, curves)
    core.check_mesh(V2, F2)
    # Each sphere is cut in two: four segments, two per part.
    assert len(np.unique(labels)) == 4
    left = V2[F2].mean(axis=1)[:, 0] < 1.5
    assert len(np.unique(labels[left])) == 2 and len(np.unique(labels[~left])) == 2
    V3, F3, L3 = core.remesh(V2, F2, labels, iterations=2)
    core.check_mesh(V3, F3)
    centres = V3[F3].mean(axis=1)[:, 0]
    assert np.any(centres < 1.5) and np.any(centres > 1.5)
    assert set(np.unique(L3)) == set(np.unique(labels))
    V4, F4, _, report = core.remove_small_angles(V3, F3)
    core.check_mesh(V4, F4)


def test_livewire_across_loose_parts_is_value_error():
    V, F = two_spheres()
    lw = core.LiveWire(V, F)
    with pytest.raises(ValueError, match="control vertices 0 and 163 lie in different parts of the mesh"):
        lw.trace([0, len(V0) + 1])
    lw.seed(0)
    with pytest.raises(ValueError, match="lie in different parts of the mesh"):
        lw.path_to(len(V0) + 1)
    with pytest.raises(ValueError, match="lie in different parts of the mesh"):
        core.segment(V, F, [([0, 5, len(V0) + 1], True)])


def test_isolated_vertex_as_control_vertex_is_value_error():
    V = np.vstack([V0, [[5.0, 5.0, 5.0]]])
    lw = core.LiveWire(V, F0)
    with pytest.raises(ValueError, match=f"{len(V0)}.*no face|no face.*{len(V0)}"):
        lw.trace([0, len(V0)])
    with pytest.raises(ValueError, match="no face"):
        lw.seed(len(V0))


# --- curves ----------------------------------------------------------------------------------------

BAD_CONTROLS = [
    ("one vertex", [3], False, "two"),
    ("empty", [], False, "two"),
    ("repeated consecutive", [3, 3, 40], False, "consecutive|repeat"),
    ("closed first == last", [3, 40, 3], True, "consecutive|repeat|first"),
    ("closed two vertices", [3, 40], True, "at least 3 distinct"),
    ("out of range", [3, 10**6], False, r"control_vertices\[1\]: vertex index 1000000 out of range"),
    ("negative", [-1, 3], False, r"control_vertices\[0\]: vertex index -1 out of range"),
    ("huge int64", np.array([3, 2**62]), False, "out of range"),
    ("float", [1.5, 2.5], False, "integer"),
    ("2-D", [[1, 2], [3, 4]], False, "1-D"),
    ("not a list", 5, False, "1-D"),
    ("a string", "0 1 2", False, "1-D|integer"),
]


@pytest.mark.parametrize("case", BAD_CONTROLS, ids=[c[0] for c in BAD_CONTROLS])
def test_bad_control_vertices(case):
    _, controls, closed, fragment = case
    with pytest.raises(ValueError, match=fragment):
        LW0.trace(controls, closed)
    with pytest.raises(ValueError, match=fragment):
        core.segment(V0, F0, [(controls, closed)])


@pytest.mark.parametrize("v", [-1, len(V0), 10**9])
def test_bad_seed_and_path_to(v):
    lw = core.LiveWire(V0, F0)
    with pytest.raises(ValueError, match="seed"):
        lw.path_to(3)
    with pytest.raises(ValueError, match=f"{v}.*out of range|out of range.*{v}"):
        lw.seed(v)
    lw.seed(3)
    with pytest.raises(ValueError, match=f"{v}.*out of range|out of range.*{v}"):
        lw.path_to(v)


@pytest.mark.parametrize("v", [2**40, -(2**40), 1.5, "3", None])
def test_seed_wrong_python_type_is_type_error(v):
    with pytest.raises(TypeError):
        LW0.seed(v)
    with pytest.raises(TypeError):
        LW0.path_to(v)


def curve_dict(**change):
    c = LW0.trace(CONTROLS0, closed=True)
    d = {"vertex": c.vertex.copy(), "edges": c.edges.copy(), "t": c.t.copy(), "closed": True}
    d.update(change)
    return d, c


def _inside(c):
    return int(np.nonzero(c.vertex < 0)[0][0])


@pytest.mark.parametrize(
    "name",
    ["vertex out of range", "edge not in mesh", "t outside", "t NaN", "too few points", "missing key", "bad shape",
     "closed not bool", "not a curve", "pair of three", "jump"],
)
def test_bad_curves_for_segment(name):
    d, c = curve_dict()
    if name == "vertex out of range":
        d["vertex"][0] = len(V0) + 3
        fragment = "point 0"
    elif name == "edge not in mesh":
        i = _inside(c)
        d["edges"][i] = [0, len(V0) - 1]
        fragment = f"point {i}"
    elif name == "t outside":
        i = _inside(c)
        d["t"][i] = 1.5
        fragment = f"point {i}"
    elif name == "t NaN":
        i = _inside(c)
        d["t"][i] = np.nan
        fragment = f"point {i}"
    elif name == "too few points":
        d = {k: (v[:2] if k != "closed" else v) for k, v in d.items()}
        fragment = "closed curve 0 has 2 points, needs at least 3"
    elif name == "missing key":
        del d["t"]
        fragment = "missing key 't'"
    elif name == "bad shape":
        d["edges"] = d["edges"][:, :1]
        fragment = r"\['edges'\]"
    elif name == "closed not bool":
        d["closed"] = "yes"
        fragment = "closed"
    elif name == "not a curve":
        d = 42
        fragment = r"curves\[0\]: expected"
    elif name == "pair of three":
        d = (CONTROLS0, True, 1)
        fragment = r"curves\[0\]: expected \(control_vertices, closed\)"
    elif name == "jump":
        # Two consecutive points far apart: on no common face.
        d["vertex"][:] = -1
        d["vertex"][0] = CONTROLS0[0]
        d["vertex"][1] = CONTROLS0[2]
        d["vertex"][2:] = c.vertex[2:]
        d["edges"][:2] = -1
        d["t"][:2] = 0
        fragment = "face|adjacent|common"
    Vc, Fc = V0.copy(), F0.copy()
    with pytest.raises((ValueError, TypeError), match=fragment):
        core.segment(V0, F0, [d])
    assert np.array_equal(V0, Vc) and np.array_equal(F0, Fc)


def test_curves_not_a_list_is_type_error():
    with pytest.raises(TypeError):
        core.segment(V0, F0, LW0.trace(CONTROLS0, closed=True))
    with pytest.raises(TypeError):
        core.segment(V0, F0, "curve")


def test_curve_from_another_mesh_is_rejected_or_valid():
    V, F = sphere(1)
    curve = LW0.trace(CONTROLS0, closed=True)  # indices of the level-2 sphere
    with pytest.raises(ValueError, match="curves\\[0\\]|point"):
        core.segment(V, F, [curve])


# --- options ---------------------------------------------------------------------------------------

BAD_OPTIONS = [
    ("remesh mode", lambda: core.remesh(V0, F0, mode="fancy"), "mode must be 'uniform' or 'adaptive', got 'fancy'"),
    ("remesh negative length", lambda: core.remesh(V0, F0, target_edge_length=-1.0), "target_edge_length must be positive"),
    ("remesh NaN length", lambda: core.remesh(V0, F0, target_edge_length=float("nan")), "target_edge_length"),
    ("remesh inf length", lambda: core.remesh(V0, F0, target_edge_length=float("inf")), "target_edge_length"),
    ("remesh tiny length", lambda: core.remesh(V0, F0, target_edge_length=1e-9), "vertices|unreasonable"),
    ("remesh iterations 0", lambda: core.remesh(V0, F0, iterations=0), "iterations must be in"),
    ("remesh iterations 1e9", lambda: core.remesh(V0, F0, iterations=10**9), "iterations must be in"),
    ("remesh target_vertices -1", lambda: core.remesh(V0, F0, target_vertices=-1), "target_vertices"),
    ("remesh target_vertices 3e7", lambda: core.remesh(V0, F0, target_vertices=3 * 10**7), "target_vertices"),
    ("remesh min > max", lambda: core.remesh(V0, F0, mode="adaptive", min_edge_length=1.0, max_edge_length=0.1), "min_edge_length"),
    ("remesh negative tolerance", lambda: core.remesh(V0, F0, mode="adaptive", tolerance=-1.0), "tolerance"),
    ("remesh feature_angle -1", lambda: core.remesh(V0, F0, feature_angle=-1.0), "feature_angle"),
    ("remesh feature_angle 200", lambda: core.remesh(V0, F0, feature_angle=200.0), "feature_angle"),
    ("remesh labels wrong length", lambda: core.remesh(V0, F0, np.zeros(3, int)), "labels has 3 values"),
    ("remesh labels negative", lambda: core.remesh(V0, F0, -np.ones(len(F0), int)), r"labels\[0\]: label -1"),
    ("remesh labels float", lambda: core.remesh(V0, F0, np.zeros(len(F0))), "labels must be an integer array"),
    ("remesh locked out of range", lambda: core.remesh(V0, F0, locked_vertices=[len(V0)]), r"locked_vertices\[0\]"),
    ("small angles min_angle 0", lambda: core.remove_small_angles(V0, F0, min_angle=0.0), "min_angle"),
    ("small angles min_angle 60", lambda: core.remove_small_angles(V0, F0, min_angle=60.0), "min_angle"),
    ("small angles min_angle -5", lambda: core.remove_small_angles(V0, F0, min_angle=-5.0), "min_angle"),
    ("small angles min_angle NaN", lambda: core.remove_small_angles(V0, F0, min_angle=float("nan")), "min_angle"),
    ("small angles max_error negative", lambda: core.remove_small_angles(V0, F0, max_error=-1.0), "max_error"),
    ("small angles max_error NaN", lambda: core.remove_small_angles(V0, F0, max_error=float("nan")), "max_error"),
    ("small angles reference not a pair", lambda: core.remove_small_angles(V0, F0, reference=(V0,)), "reference"),
    ("small angles reference bad faces", lambda: core.remove_small_angles(V0, F0, reference=(V0, F0 + 1000)), "reference F0"),
    ("small angles labels wrong length", lambda: core.remove_small_angles(V0, F0, np.zeros(2, int)), "labels has 2 values"),
    ("small angles locked negative", lambda: core.remove_small_angles(V0, F0, locked_vertices=[-2]), r"locked_vertices\[0\]"),
    ("livewire metric", lambda: core.LiveWire(V0, F0, metric="euclid"), "metric must be 'anisotropic' or 'isotropic', got 'euclid'"),
    ("livewire steiner -1", lambda: core.LiveWire(V0, F0, steiner_points=-1), "steiner_points"),
    ("livewire steiner 1e6", lambda: core.LiveWire(V0, F0, steiner_points=10**6), "steiner_points"),
    ("segment method", lambda: core.segment(V0, F0, [], method="slice"), "method must be 'refine' or 'cut', got 'slice'"),
    ("icosphere level -1", lambda: core.icosphere(-1), "icosphere: level"),
    ("icosphere level 30", lambda: core.icosphere(30), "icosphere: level"),
    ("torus r > R", lambda: core.torus(1.0, 2.0, 8, 8), "torus"),
    ("torus NaN", lambda: core.torus(float("nan"), 0.5, 8, 8), "torus"),
    ("torus inf", lambda: core.torus(float("inf"), 0.5, 8, 8), "torus"),
    ("torus huge", lambda: core.torus(1.0, 0.5, 10**5, 10**5), "torus.*faces"),
    ("cylinder n 2", lambda: core.cylinder(1.0, 1.0, 2, 2), "cylinder"),
    ("cylinder inf height", lambda: core.cylinder(1.0, float("inf"), 8, 2), "cylinder"),
    ("cylinder huge", lambda: core.cylinder(1.0, 1.0, 10**5, 10**5), "cylinder.*faces"),
    ("box 0", lambda: core.box(0), "box"),
    ("box huge", lambda: core.box(10**5), "box.*faces"),
    ("subdivide negative", lambda: core.subdivide(V0, F0, -1), "times"),
    ("subdivide 1e9", lambda: core.subdivide(V0, F0, 10**9), "times|faces"),
    ("subdivide too many faces", lambda: core.subdivide(V0, F0, 12), "faces"),
    ("read_mesh missing", lambda: core.read_mesh("/nonexistent/x.off"), "/nonexistent/x.off"),
    ("read_mesh unknown extension", lambda: core.read_mesh(__file__), "test_bad_input.py"),
    ("read_mesh directory", lambda: core.read_mesh(os.path.dirname(__file__) + "/x.off"), "x.off"),
    ("write_mesh unknown extension", lambda: core.write_mesh("/tmp/lwr_bad.xyz", V0, F0), "xyz|extension"),
]


@pytest.mark.parametrize("case", BAD_OPTIONS, ids=[c[0] for c in BAD_OPTIONS])
def test_bad_options_are_value_errors(case):
    _, call, fragment = case
    Vc, Fc = V0.copy(), F0.copy()
    with pytest.raises(ValueError, match=fragment):
        call()
    assert np.array_equal(V0, Vc) and np.array_equal(F0, Fc)


@pytest.mark.parametrize(
    "call",
    [lambda: core.remesh(V0, F0, iterations=10**20), lambda: core.icosphere(2**40), lambda: core.box("3"),
     lambda: core.remesh(V0, F0, mode=3), lambda: core.segment(V0, F0, [], method=None),
     lambda: core.LiveWire(V0, F0, steiner_points=2**40),
         lambda: core.remesh(V0, F0, target_vertices=10**12)],
)
def test_wrong_python_types_are_type_errors(call):
    with pytest.raises(TypeError):
        call()


def test_write_mesh_refused_by_the_file_system_is_os_error():
    with pytest.raises(OSError, match="/nonexistent/dir/x.off"):
        core.write_mesh("/nonexistent/dir/x.off", V0, F0)


@pytest.mark.parametrize("content", [b"", b"OFF\n", b"OFF\n3 1 0\n0 0 0\n1 0 0\n", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
                                     b"OFF\n99999999999 1 0\n", b"OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", b"\x00\xff" * 50])
def test_read_mesh_bad_files(tmp_path, content):
    path = tmp_path / "bad.off"
    path.write_bytes(content)
    with pytest.raises(ValueError, match="bad.off"):
        core.read_mesh(str(path))


# --- progress callbacks ---------------------------------------------------------------------------

class Boom(Exception):
    pass


def raising(_fraction):
    raise Boom("from the callback")


def stopping(_fraction):
    return False


PROGRESS_ENTRIES = {
    "remesh": lambda V, F, p: core.remesh(V, F, iterations=2, progress=p),
    "remesh adaptive": lambda V, F, p: core.remesh(V, F, mode="adaptive", iterations=2, progress=p),
    "remove_small_angles": lambda V, F, p: core.remove_small_angles(V, F, progress=p, min_angle=40.0),
}


@pytest.mark.parametrize("entry", sorted(PROGRESS_ENTRIES))
@pytest.mark.parametrize("callback,error", [(raising, Boom), (stopping, core.Cancelled)], ids=["raises", "false"])
def test_progress_callbacks_cancel_cleanly(entry, callback, error):
    V, F = core.read_mesh(os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data", "meshes", "fandisk.off")) \
        if os.path.exists(os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data", "meshes", "fandisk.off")) \
        else sphere(3)
    Vc, Fc = V.copy(), F.copy()
    with pytest.raises(error):
        PROGRESS_ENTRIES[entry](V, F, callback)
    assert np.array_equal(V, Vc) and np.array_equal(F, Fc)
    # The module still works afterwards.
    core.check_mesh(V, F)


def test_progress_callback_not_callable_is_an_error():
    with pytest.raises((TypeError, ValueError)):
        core.remesh(V0, F0, iterations=1, progress=5)


# --- results are valid and inputs untouched on good input ----------------------------------------

def test_good_inputs_untouched_by_every_entry_point():
    V, F = V0.copy(), F0.copy()
    labels = np.zeros(len(F), np.int32)
    for fn in ALL.values():
        call_ok(fn, V, F)
    core.remesh(V, F, labels, iterations=1)
    core.remove_small_angles(V, F, labels)
    core.segment(V, F, [(np.array(CONTROLS0), True)])
    assert np.array_equal(V, V0) and np.array_equal(F, F0) and not labels.any()
