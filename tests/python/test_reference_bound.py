"""segment_remesh(reference=(V0, F0)): phase 2 keeps its bound against the reference (the input
that a segmentation moved vertices off), not against the mesh it was given."""
import numpy as np
import pytest

from livewire_remesh import core


def _sphere_and_moved_band():
    """A unit icosphere in two labels, and a copy with the band around the label boundary moved
    inwards by half the default bound: as far as core.segment's refine may move vertices."""
    V, F = core.icosphere(4)
    V, F = np.asarray(V), np.asarray(F)
    bound = 0.002 * core.bounding_box_diagonal(V)
    labels = (V[F].mean(1)[:, 2] > 0).astype(np.int32)
    moved = V.copy()
    band = np.abs(V[:, 2]) < 0.2
    moved[band] *= 1 - 0.5 * bound  # unit sphere: the radial shift is 0.5 * bound
    return V, F, moved, labels


def test_the_bound_is_kept_against_the_reference():
    V, F, moved, labels = _sphere_and_moved_band()
    own = core.segment_remesh(moved, F, labels, mode="adaptive", return_report=True)
    ref = core.segment_remesh(moved, F, labels, mode="adaptive", reference=(V, F), return_report=True)
    # Against its own input the shift and the bound stack up beyond the bound ...
    assert core.hausdorff_percent(V, F, own[0], own[1]) > 0.2
    # ... against the reference the bound holds.
    assert core.hausdorff_percent(V, F, ref[0], ref[1]) <= 0.2
    assert ref[3]["small_angles"]["bad_after"] == 0
    assert core.quality(ref[0], ref[1])["angle_min"] >= 30.0


def test_the_default_bound_is_of_the_references_diagonal():
    V, F, moved, labels = _sphere_and_moved_band()
    big = 2.0 * V
    report = core.segment_remesh(moved, F, labels, reference=(big, F), return_report=True)[3]
    assert report["max_error"] == pytest.approx(0.002 * core.bounding_box_diagonal(big))


@pytest.mark.parametrize("reference, message", [
    ("not a mesh", "reference"),
    ((np.zeros((4, 3)),), "reference"),
    ((np.zeros((4, 2)), np.array([[0, 1, 2]])), "reference V0"),
    ((np.zeros((4, 3)), np.array([[0, 1, 9]])), "reference F0"),
    ((np.zeros((4, 3)), np.zeros((0, 3), dtype=np.int32)), "reference F0"),
])
def test_a_bad_reference_is_refused(reference, message):
    V, F, moved, labels = _sphere_and_moved_band()
    with pytest.raises(ValueError, match=message):
        core.segment_remesh(moved, F, labels, reference=reference)
