import os

import numpy as np
import pytest

from mesh_paths import shared_mesh
from livewire_remesh import core


def _sphere(level=3):
    return core.icosphere(level)


def test_uniform_remesh_returns_valid_mesh_and_labels():
    V, F = _sphere(3)
    V2, F2, L2 = core.remesh(V, F, target_edge_length=0.15)
    core.check_mesh(V2, F2)
    assert L2.dtype == np.int32 and L2.shape == (len(F2),) and (L2 == 0).all()
    q = core.quality(V2, F2)
    assert q["angle_min"] > 25.0


def test_locked_vertices_bit_identical_and_labels_kept():
    V, F = _sphere(3)
    labels = (V[F].mean(axis=1)[:, 2] > 0).astype(np.int32)
    locked = np.arange(0, len(V), 9)
    V2, F2, L2 = core.remesh(V, F, labels, target_edge_length=0.2, locked_vertices=locked)
    for p in V[locked]:
        assert (V2 == p).all(axis=1).any()
    assert set(np.unique(L2)) == {0, 1}


def test_adaptive_mode_runs():
    V, F = _sphere(4)
    V = V * np.array([1.0, 1.0, 3.0])
    V2, F2, _ = core.remesh(V, F, mode="adaptive", tolerance=0.005, iterations=3)
    core.check_mesh(V2, F2)
    assert len(V2) < len(V)


def test_cancel_raises_and_leaves_input_untouched():
    V, F = _sphere(3)
    V0, F0 = V.copy(), F.copy()
    with pytest.raises(core.Cancelled):
        core.remesh(V, F, progress=lambda f: False)
    assert (V == V0).all() and (F == F0).all()


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(mode="fancy"), "mode"),
        (dict(target_edge_length=-1.0), "target_edge_length"),
        (dict(target_vertices=-1), "target_vertices"),
        (dict(tolerance=-1.0), "tolerance"),
        (dict(iterations=0), "iterations"),
        (dict(iterations=1001), "iterations"),
        (dict(locked_vertices=np.array([10**6])), "locked_vertices"),
        (dict(min_edge_length=0.5, max_edge_length=0.1), "min_edge_length"),
        (dict(max_error=-1.0), "max_error"),
    ],
)
def test_invalid_options_raise_value_error(kwargs, name):
    V, F = _sphere(1)
    with pytest.raises(ValueError, match=name):
        core.remesh(V, F, **kwargs)


def _read_off(path):
    """Minimal OFF reader for this test (triangles only)."""
    with open(path) as f:
        tokens = f.read().split()
    assert tokens[0] == "OFF"
    nv, nf = int(tokens[1]), int(tokens[2])
    V = np.array(tokens[4 : 4 + 3 * nv], dtype=float).reshape(nv, 3)
    F = np.array(tokens[4 + 3 * nv : 4 + 3 * nv + 4 * nf], dtype=np.int64).reshape(nf, 4)[:, 1:]
    return V, F


def test_lion_head_vertex_count_and_quality():
    V, F = _read_off(shared_mesh("lion-head.off"))
    V2, F2, _ = core.remesh(V, F, target_vertices=8356)
    assert abs(len(V2) - 8356) <= 0.02 * 8356
    q = core.quality(V2, F2)
    # The paper's RAR row (Table 2, lion head), and the error bound.
    assert q["angle_min"] >= 21.61 and q["q_min"] >= 0.439 and q["q_avg"] >= 0.8667
    assert q["angle_max"] <= 119.87 and q["small_angle_percent"] <= 0.29 and q["ar_max"] <= 2.27
    assert core.hausdorff_percent(V, F, V2, F2) <= 0.5


@pytest.mark.parametrize("name", ["camel", "elephant", "fandisk", "knot1", "lion-head",
                                  "mannequin-devil"])
def test_uniform_vertex_count_stays_bounded(name):
    """With target_vertices and the error bound, the count may grow only as far as the reported
    vertex goal, itself at most 4x the target (a regression: a feedback once split
    mannequin-devil without end)."""
    V, F = core.read_mesh(shared_mesh(name + ".off"))
    V2, F2, _, report = core.remesh(V, F, target_vertices=len(V), return_report=True)
    assert len(V) <= report["vertex_goal"] <= 4 * len(V)
    assert len(V2) <= 1.1 * report["vertex_goal"]


def test_plain_rar_keeps_the_fins_angles():
    """Without error control (CGAL's setting in bench/), lion-head at its mean edge length: the
    short edges beside the mane's fins may collapse, so no angle is left below 28 degrees (CGAL
    leaves 26.69 there), and the surface still stays within 0.75% (CGAL: 1.09%)."""
    V, F = core.read_mesh(shared_mesh("lion-head.off"))
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    E = np.unique(E, axis=0)
    length = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean()
    V2, F2, _ = core.remesh(V, F, target_edge_length=length, max_error=float("inf"))
    core.check_mesh(V2, F2)
    assert core.quality(V2, F2)["angle_min"] >= 28.0
    assert core.hausdorff_percent(V, F, V2, F2) <= 0.75


@pytest.fixture
def thread_setting():
    yield core.set_threads
    core.set_threads(0)


def test_thread_count_changes_speed_only(thread_setting):
    V, F = _sphere(4)
    labels = (V[F].mean(axis=1)[:, 2] > 0.3).astype(np.int32)
    runs = []
    for threads in (1, 3):
        thread_setting(threads)
        assert core.threads() == threads
        V2, F2, L2, report = core.segment_remesh(V, F, labels, target_edge_length=0.08, return_report=True)
        runs.append((V2, F2, L2, core.hausdorff_percent(V, F, V2, F2)))
    (Va, Fa, La, ha), (Vb, Fb, Lb, hb) = runs
    assert np.array_equal(Va, Vb) and np.array_equal(Fa, Fb) and np.array_equal(La, Lb)
    assert ha == hb


def test_thread_setting_rejects_negative_and_zero_means_every_core(thread_setting):
    with pytest.raises(ValueError, match="threads must be >= 0"):
        thread_setting(-1)
    thread_setting(0)
    assert core.threads() == (os.cpu_count() or 1)
