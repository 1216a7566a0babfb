import numpy as np
import pytest

from livewire_remesh import core


def test_check_mesh_accepts_primitives():
    for V, F in (core.icosphere(2), core.torus(2.0, 0.5, 16, 8), core.cylinder(1, 2, 12, 3), core.box(2)):
        degenerate = core.check_mesh(V, F)
        assert degenerate.dtype == np.int32 and len(degenerate) == 0
        assert V.dtype == np.float64 and F.dtype == np.int32


def _grid_with_a_cap():
    """A flat 4 x 4 grid whose vertex 6 is moved onto the middle of the opposite edge of one of
    its faces: that face has no area."""
    n = 5
    V = np.array([[i, j, 0.0] for j in range(n) for i in range(n)])
    F = np.array([[j * n + i, j * n + i + 1, (j + 1) * n + i + 1] for j in range(n - 1) for i in range(n - 1)]
                 + [[j * n + i, (j + 1) * n + i + 1, (j + 1) * n + i] for j in range(n - 1) for i in range(n - 1)],
                 dtype=np.int32)
    face = int(np.nonzero((F == 6).any(axis=1))[0][0])
    a, b = [v for v in F[face] if v != 6]
    V[6] = 0.5 * (V[a] + V[b])
    return V, F, face


def test_check_mesh_names_degenerate_faces_and_the_pipeline_leaves_none():
    V, F, face = _grid_with_a_cap()
    degenerate = core.check_mesh(V, F)
    assert face in degenerate.tolist()
    assert core.DEGENERATE_ANGLE > 0
    V2, F2, _, report = core.segment_remesh(V, F, max_error=float("inf"),
                                    return_report=True)
    assert len(core.check_mesh(V2, F2)) == 0
    assert report["degenerate_left"] == 0


def test_segment_remesh_reports_the_box_corners_and_edges_it_keeps():
    V, F = core.box(2)
    labels = (V[F].mean(axis=1)[:, 0] > 0).astype(np.int32)
    V2, F2, _, report = core.segment_remesh(V, F, labels, return_report=True)
    assert report["kept_corners"] == 8 and report["kept_creases"] > 0 and report["boundary_edges"] > 0
    corners = V[(np.abs(V) == np.abs(V).max(axis=0)).all(axis=1)]
    assert len(corners) == 8
    for corner in corners:
        assert np.min(np.linalg.norm(V2 - corner, axis=1)) < 1e-9


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda V, F: (V, F[:, :2]), "must be an (n, 3) array"),
        (lambda V, F: (V, F.astype(np.float64)), "must be an integer array"),
        (lambda V, F: (V, np.where(F == 0, 2**32, F.astype(np.int64))), "out of range"),
        (lambda V, F: (V, np.where(F == 0, -1, F)), "out of range"),
        (lambda V, F: (np.where(V == V[3, 0], np.nan, V), F), "non-finite"),
        (lambda V, F: (V, np.vstack([F, F[:1]])), "duplicate face"),
        (lambda V, F: (V, np.vstack([F[1:], F[:1, ::-1]])), "same direction"),
        (lambda V, F: (V, F[:, [0, 0, 2]]), "repeats a vertex"),
        (lambda V, F: (V, F[:0]), "no faces"),
    ],
)
def test_check_mesh_names_the_problem(mutate, message):
    V, F = core.icosphere(1)
    V2, F2 = mutate(V.copy(), F.copy())
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        core.check_mesh(V2, F2)


def test_quality_of_icosphere():
    V, F = core.icosphere(3)
    q = core.quality(V, F)
    assert set(q) == {"vertices", "faces", "q_min", "q_avg", "angle_min", "angle_min_avg", "angle_max",
                      "small_angle_percent", "ar_max", "ar_avg", "regular_percent"}
    assert q["faces"] == 1280 and q["small_angle_percent"] == 0.0 and q["regular_percent"] == 100.0
    angles = core.face_min_angles(V, F)
    assert angles.shape == (1280,) and abs(angles.min() - q["angle_min"]) < 1e-12
    wide = core.face_max_angles(V, F)
    assert wide.shape == (1280,) and abs(wide.max() - q["angle_max"]) < 1e-12
    assert (wide >= 60.0 - 1e-9).all() and (wide >= angles).all()


def test_face_max_angles_of_a_right_triangle():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float64)
    F = np.array([[0, 1, 2]], dtype=np.int32)
    assert core.face_max_angles(V, F)[0] == pytest.approx(90.0)
    assert core.face_min_angles(V, F)[0] == pytest.approx(45.0)


def test_orient_faces_repairs_mixed_normals():
    V, F = core.icosphere(3)
    G = F.copy()
    G[::3] = G[::3][:, [0, 2, 1]]
    with pytest.raises(ValueError, match="same direction"):
        core.check_mesh(V, G)
    F2, flipped = core.orient_faces(V, G)
    assert flipped == len(G[::3])
    assert np.array_equal(F2, F)
    assert np.array_equal(G[1::3], F[1::3]), "input modified in place"
    core.check_mesh(V, F2)
    F3, none = core.orient_faces(V, F)
    assert none == 0 and np.array_equal(F3, F)


@pytest.mark.parametrize("F, message", [
    ([[0, 1, 2], [1, 0, 3], [0, 1, 4]], r"edge \(0, 1\) is shared by 3 faces"),
    ([[0, 1, 1]], "degenerate face 0: repeats a vertex"),
])
def test_orient_faces_names_what_cannot_be_oriented(F, message):
    V = np.random.default_rng(0).random((5, 3))
    with pytest.raises(ValueError, match=message):
        core.orient_faces(V, np.array(F))


def _spheres_touching_at_vertex_0():
    """Two icospheres, the second point-mirrored through the first's vertex 0 and joined there."""
    V, F = core.icosphere(2)
    n = len(V)
    G = np.where(F == 0, 0, F + n - 1)    # the mirror's vertex 0 is the first's
    return np.vstack([V, (2 * V[0] - V)[1:]]), np.vstack([F, G]).astype(np.int32)


def test_split_nonmanifold_vertices_gives_each_fan_its_vertex():
    V, F = _spheres_touching_at_vertex_0()
    with pytest.raises(ValueError, match="non-manifold vertex 0"):
        core.check_mesh(V, F)
    V2, F2, copies = core.split_nonmanifold_vertices(V, F)
    assert copies == 1 and len(V2) == len(V) + 1
    assert np.array_equal(V2[:len(V)], V) and np.array_equal(V2[-1], V[0])
    changed = F2 != F
    assert np.all(F[changed] == 0) and np.all(F2[changed] == len(V))
    assert changed.sum() == 5    # the second sphere's fan around its tip (valence 5)
    core.check_mesh(V2, F2)
    # A manifold mesh comes back as it was; a bad index is named.
    W, G = core.icosphere(1)
    W2, G2, none = core.split_nonmanifold_vertices(W, G)
    assert none == 0 and np.array_equal(W2, W) and np.array_equal(G2, G)
    with pytest.raises(ValueError, match="out of range"):
        core.split_nonmanifold_vertices(W, np.where(G == 3, len(W), G))
