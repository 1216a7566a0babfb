"""core.transfer_corner_values: face-corner values (UV maps, colours) carried onto another mesh
of the same surface by projection."""

import numpy as np
import pytest

from livewire_remesh import core


def _linear(P):
    """A value field linear in position: barycentric interpolation reproduces it exactly on a
    surface made of the same planes."""
    return np.column_stack([P @ (1.0, 2.0, -0.5), P @ (-0.3, 0.1, 0.7) + 1.0])


def test_same_mesh_takes_its_own_values_exactly():
    V, F = core.icosphere(2)
    rng = np.random.default_rng(3)
    values = rng.random((3 * len(F), 3)).astype(np.float32).astype(np.float64)
    out = core.transfer_corner_values(V, F, values, V, F)
    assert out.shape == values.shape
    assert np.array_equal(out, values)     # exact: the UVs of untouched faces stay identical


def test_seams_follow_the_corners_own_triangle():
    """Values that jump across every edge (each triangle its own constant): each corner of a
    permuted copy of the mesh takes its own triangle's value, not a neighbour's."""
    V, F = core.box(3)
    values = np.repeat(np.arange(len(F), dtype=np.float64), 3)[:, None]
    perm = np.random.default_rng(1).permutation(len(F))
    out = core.transfer_corner_values(V, F, values, V, F[perm][:, [1, 2, 0]])
    assert np.array_equal(out.reshape(-1, 3)[:, 0], perm.astype(np.float64))


def test_subdivided_mesh_interpolates_a_linear_field():
    V, F = core.box(2)
    values = _linear(V[F].reshape(-1, 3))
    V2, F2 = core.subdivide(V, F, 2)
    out = core.transfer_corner_values(V, F, values, V2, F2)
    assert out.shape == (3 * len(F2), 2)
    # a box's faces are planar, so the field is reproduced on every subdivided corner that lies
    # on the same face as the source triangle found (corners on box edges may see another face,
    # where the field is the same: it depends on position only)
    assert np.allclose(out, _linear(V2[F2].reshape(-1, 3)), atol=1e-9)


def test_projects_from_off_the_surface():
    V, F = core.box(2)
    values = _linear(V[F].reshape(-1, 3))
    out = core.transfer_corner_values(V, F, values, V * 1.001, F)
    assert np.allclose(out, values, atol=0.02)


@pytest.mark.parametrize("args, message", [
    (lambda V, F, A: (V, F[:0], A[:0], V, F), "source has no faces"),
    (lambda V, F, A: (V, F, A, V, F[:0]), "target has no faces"),
    (lambda V, F, A: (V, F, A[:-1], V, F), "rows of values"),
    (lambda V, F, A: (V, F, A.ravel(), V, F), "2-D array"),
    (lambda V, F, A: (V, F, np.where(A == A[0, 0], np.nan, A), V, F), "not finite"),
    (lambda V, F, A: (V, F, A, V, np.where(F == 0, len(V), F)), "out of range"),
])
def test_bad_input_is_named(args, message):
    V, F = core.icosphere(1)
    A = np.ones((3 * len(F), 2))
    with pytest.raises(ValueError, match=message):
        core.transfer_corner_values(*args(V, F, A))
