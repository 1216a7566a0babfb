import numpy as np
import pytest

from mesh_paths import shared_mesh
from livewire_remesh import core

MESHES = ["lion-head", "fandisk", "elephant", "camel", "mannequin-devil", "knot1"]


@pytest.mark.parametrize("name", MESHES)
def test_shared_mesh_has_no_angle_below_30_and_stays_close(name):
    V, F = core.read_mesh(shared_mesh(name + ".off"))
    V2, F2, labels, report = core.remove_small_angles(V, F)
    assert labels is None
    core.check_mesh(V2, F2)
    angles = core.face_min_angles(V2, F2)
    assert report["bad_after"] == int((angles < 30.0).sum())
    assert report["bad_after"] == 0, f"{name}: {report['bad_after']} triangles below 30 degrees"
    assert core.hausdorff_percent(V, F, V2, F2) <= 0.3


def _largest_angles(V, F):
    P = V[F]
    out = []
    for i in range(3):
        u, w = P[:, (i + 1) % 3] - P[:, i], P[:, (i + 2) % 3] - P[:, i]
        c = (u * w).sum(1) / np.linalg.norm(u, axis=1) / np.linalg.norm(w, axis=1)
        out.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    return np.max(out, axis=0)


@pytest.mark.parametrize("name", ["lion-head", "camel", "mannequin-devil"])
def test_wide_angles_are_repaired_after_the_small_ones(name):
    """The inputs have angles up to 179.9 degrees: with max_angle the result has none above it
    (and still none below min_angle); with max_angle=180 they are only counted."""
    V, F = core.read_mesh(shared_mesh(name + ".off"))
    V2, F2, _, report = core.remove_small_angles(V, F, max_angle=110.0)
    wide = int((_largest_angles(V2, F2) > 110.0).sum())
    assert report["wide_before"] > 0 and report["wide_after"] == wide == 0
    assert report["bad_after"] == 0
    _, _, _, off = core.remove_small_angles(V, F, max_angle=180.0)
    assert off["wide_before"] == off["wide_after"] == 0
    _, _, _, counted = core.remove_small_angles(V, F, max_angle=179.0)
    assert counted["wide_before"] == int((_largest_angles(V, F) > 179.0).sum())


def test_labels_follow_faces_and_locked_vertices_stay():
    V, F = core.read_mesh(shared_mesh("camel.off"))
    # two labels split by a plane; lock every vertex of the first 100
    centroids = V[F].mean(axis=1)
    labels = (centroids[:, 0] > np.median(centroids[:, 0])).astype(np.int32)
    locked = np.arange(100, dtype=np.int32)
    V2, F2, labels2, report = core.remove_small_angles(V, F, labels, min_angle=30.0, locked_vertices=locked)
    assert labels2.shape == (F2.shape[0],)
    assert set(np.unique(labels2)) == {0, 1}
    # labels still split by (roughly) the same plane: faces far from it keep their side
    c2 = V2[F2].mean(axis=1)
    far = np.abs(c2[:, 0] - np.median(centroids[:, 0])) > 0.05 * np.ptp(V[:, 0])
    assert np.all(labels2[far] == (c2[far, 0] > np.median(centroids[:, 0])))
    # locked vertices keep their exact positions (they are never removed, so they are still there)
    kept = {tuple(p) for p in V2}
    assert all(tuple(p) in kept for p in V[locked])
    assert report["bad_after"] == int((core.face_min_angles(V2, F2) < 30.0).sum())


def test_reference_and_bad_arguments():
    V, F = core.read_mesh(shared_mesh("knot1.off"))
    V2, F2, _, r = core.remove_small_angles(V, F, reference=(V, F), min_angle=35.0, max_error=0.002 * np.linalg.norm(np.ptp(V, axis=0)))
    assert r["bad_before"] > 0 and r["bad_after"] == 0
    with pytest.raises(ValueError, match="min_angle_deg"):
        core.remove_small_angles(V, F, min_angle=70.0)
    with pytest.raises(ValueError, match="max_error"):
        core.remove_small_angles(V, F, max_error=-1.0)
    for bad in (50.0, 200.0, float("nan")):
        with pytest.raises(ValueError, match="max_angle_deg must be in"):
            core.remove_small_angles(V, F, max_angle=bad)
        with pytest.raises(ValueError, match="max_angle_deg must be in"):
            core.segment_remesh(V, F, max_angle=bad)
    for bad in (-1, 101):
        with pytest.raises(ValueError, match="quality_sweeps must be in"):
            core.remove_small_angles(V, F, quality_sweeps=bad)
        with pytest.raises(ValueError, match="quality_sweeps must be in"):
            core.segment_remesh(V, F, quality_sweeps=bad)
    with pytest.raises(ValueError, match="reference"):
        core.remove_small_angles(V, F, reference=(V,))
    with pytest.raises(ValueError, match="locked_vertices"):
        core.remove_small_angles(V, F, locked_vertices=np.array([len(V)]))


def test_cancel():
    V, F = core.read_mesh(shared_mesh("camel.off"))
    with pytest.raises(core.Cancelled):
        core.remove_small_angles(V, F, progress=lambda f: False)
