import numpy as np
import pytest

from mesh_paths import shared_mesh
from livewire_remesh import core


def test_lion_head_reproduces_table1_input_row():
    V, F = core.read_mesh(shared_mesh("lion-head.off"))
    q = core.quality(V, F)
    assert q["vertices"] == 8356
    assert q["q_min"] == pytest.approx(0.1118, abs=0.00005)
    assert q["q_avg"] == pytest.approx(0.5985, abs=0.0005)
    assert q["angle_min"] == pytest.approx(4.46, abs=0.05)
    assert q["angle_min_avg"] == pytest.approx(30.4, abs=0.05)
    assert q["angle_max"] == pytest.approx(164.7, abs=0.05)
    assert q["small_angle_percent"] == pytest.approx(48.6, abs=0.05)
    assert q["regular_percent"] == pytest.approx(90.5, abs=0.3)


def test_hausdorff_percent_of_shifted_copy():
    V, F = core.icosphere(3)
    assert core.hausdorff_percent(V, F, V, F) < 1e-9
    shifted = V * 1.01  # every point 0.01 further out; bbox diagonal of the unit sphere is 2*sqrt(3)
    expected = 100 * 0.01 / (2 * np.sqrt(3))
    assert core.hausdorff_percent(V, F, shifted, F) == pytest.approx(expected, rel=0.02)


def test_hausdorff_spacing_reads_a_peak_between_the_default_samples():
    # A square with a notch from its top edge down to (0.3, 0.3) against the whole square: the
    # peak, 0.099 at (0.3, 1) on the square's top edge, lies between the default samples.
    A = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0.4, 1, 0], [0.3, 0.3, 0], [0.2, 1, 0], [0, 1, 0]], float)
    FA = np.array([[0, 1, 4], [1, 2, 3], [1, 3, 4], [0, 4, 5], [0, 5, 6]])
    B = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    FB = np.array([[0, 1, 2], [0, 2, 3]])
    peak = 100 * 0.07 / np.sqrt(0.5) / np.sqrt(2)
    assert core.hausdorff_percent(A, FA, B, FB) < 0.8 * peak
    assert core.hausdorff_percent(A, FA, B, FB, spacing=0.002) == pytest.approx(peak, abs=0.1)
    with pytest.raises(ValueError, match="spacing"):
        core.hausdorff_percent(A, FA, B, FB, spacing=-1)


def test_closest_faces_finds_each_face_centroid():
    V, F = core.icosphere(2)
    centroids = V[F].mean(axis=1)
    assert np.array_equal(core.closest_faces(V, F, centroids), np.arange(len(F)))


@pytest.mark.parametrize("ext", ["off", "obj", "ply", "stl"])
def test_write_read_round_trip(tmp_path, ext):
    V, F = core.torus(2.0, 0.5, 12, 6)
    path = str(tmp_path / f"torus.{ext}")
    core.write_mesh(path, V, F)
    V2, F2 = core.read_mesh(path)
    assert F2.shape == F.shape
    tol = 1e-6 if ext == "stl" else 0  # STL stores single precision
    assert np.allclose(V2[F2], V[F], atol=tol, rtol=0)


def test_read_mesh_errors_name_the_file(tmp_path):
    bad = tmp_path / "broken.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    with pytest.raises(ValueError, match="broken.off"):
        core.read_mesh(str(bad))
    with pytest.raises(ValueError, match="missing.obj"):
        core.read_mesh(str(tmp_path / "missing.obj"))


def test_hausdorff_reports_progress_and_cancels():
    V, F = core.icosphere(6)
    seen = []
    core.set_threads(1)      # the slices between reports keep enough work for every thread
    try:
        d = core.hausdorff_percent(V, F, 1.01 * V, F, progress=lambda f: seen.append(f) or True)
    finally:
        core.set_threads(0)
    assert d == pytest.approx(core.hausdorff_percent(V, F, 1.01 * V, F))
    assert seen == sorted(seen) and seen[0] == 0.0 and seen[-1] == 1.0 and len(seen) > 10
    calls = []
    with pytest.raises(core.Cancelled):
        core.hausdorff_percent(V, F, 1.01 * V, F,
                               progress=lambda f: calls.append(f) or len(calls) < 5)
