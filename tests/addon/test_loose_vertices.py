"""Loose vertices (used by no face): the add-on keeps them in the arrays it checks, so that vertex
indices stay the mesh's own, and the remesh leaves them out without letting them change anything
else (a far one would widen the bounding box the error bound and the Hausdorff percentage are
taken of)."""

import numpy as np
import pytest

from livewire_remesh import core, pipeline

FAR = [[5.0, 5.0, 5.0]]


def _sphere():
    return pipeline.as_arrays(*core.icosphere(2))


def test_a_loose_vertex_changes_no_result():
    V, F = _sphere()
    curves = [([0, 5, 20], True)]
    plain = pipeline.remesh_job(V, F, None, curves)
    # The loose vertex first, so that every index behind it moves.
    V1 = np.vstack([FAR, V])
    F1 = (F + 1).astype(F.dtype)
    loose = pipeline.remesh_job(V1, F1, None, [([1, 6, 21], True)])
    assert np.array_equal(loose.V, plain.V) and np.array_equal(loose.F, plain.F)
    assert np.array_equal(loose.labels, plain.labels)
    assert loose.hausdorff == plain.hausdorff and loose.bound == plain.bound
    assert np.bincount(loose.F.ravel(), minlength=len(loose.V)).min() > 0


def test_a_loose_control_vertex_is_named():
    V, F = _sphere()
    V1 = np.vstack([V, FAR])
    with pytest.raises(ValueError, match="control vertex %d lies on no face" % len(V)):
        pipeline.remesh_job(V1, F, None, [([0, 5, len(V)], True)])


def test_segment_remesh_ignores_a_loose_vertex():
    V, F = _sphere()
    labels = (V[F].mean(axis=1)[:, 0] > 0).astype(np.int32)
    plain = core.segment_remesh(V, F, labels, return_report=True)
    loose = core.segment_remesh(np.vstack([V, FAR]), F, labels, return_report=True)
    for a, b in zip(plain[:3], loose[:3]):
        assert np.array_equal(a, b)
