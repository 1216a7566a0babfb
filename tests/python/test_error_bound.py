"""The two-phase pipeline on every shared mesh, with the one curve rule of bench/pipeline_table.py:
no angle left below min_angle nor above the default max_angle, and the surface within 0.3% of the input's bbox diagonal
(two-sided sampled Hausdorff distance) on every one; and the pipeline's mean quality at least plain RAR's."""
import os
import sys

import pytest

from mesh_paths import ROOT, shared_mesh
from livewire_remesh import core

sys.path.insert(0, os.path.join(ROOT, "bench"))
from pipeline_table import section_controls  # noqa: E402  (the same curve as the bench table)

MESHES = ["camel", "elephant", "fandisk", "knot1", "lion-head", "mannequin-devil"]

_segmented = {}


def segmented(name):
    if name not in _segmented:
        V, F = core.read_mesh(shared_mesh(name + ".off"))
        curve = core.LiveWire(V, F).trace(section_controls(V, F), closed=True)
        _segmented[name] = (V, F) + tuple(core.segment(V, F, [curve], method="refine"))
    return _segmented[name]


@pytest.mark.parametrize("min_angle", [30.0, 35.0])
@pytest.mark.parametrize("mode", ["uniform", "adaptive"])
@pytest.mark.parametrize("name", MESHES)
def test_pipeline_removes_small_angles_within_error_bound(name, mode, min_angle):
    V, F, Vs, Fs, Ls = segmented(name)
    target = dict(target_vertices=len(V)) if mode == "uniform" else {}
    Vo, Fo, Lo, report = core.segment_remesh(Vs, Fs, Ls, mode=mode, min_angle=min_angle,
                                             reference=(V, F), return_report=True, **target)
    assert len(core.check_mesh(Vo, Fo)) == 0   # no degenerate face
    assert report["degenerate_left"] == 0
    assert report["small_angles"]["bad_after"] == 0
    assert report["small_angles"]["wide_after"] == 0
    q = core.quality(Vo, Fo)
    assert q["angle_min"] >= min_angle
    assert q["angle_max"] <= 112.5  # the default max_angle (the paper's own theta_max on lion-head)
    assert core.hausdorff_percent(V, F, Vo, Fo) <= 0.3


@pytest.mark.parametrize("name, mode", [("knot1", "uniform"), ("lion-head", "uniform"),
                                        ("fandisk", "adaptive")])
def test_pipeline_quality_at_least_plain_rar(name, mode):
    """Phase 2's quality pass: Q_avg of segment + both phases >= plain RAR's, with no angle
    outside [30, 112.5]; uniform at about the same vertex count (the input's). fandisk adaptive
    is the hard case: plain RAR refines its creases instead of keeping them (7x the vertices)."""
    V, F, Vs, Fs, Ls = segmented(name)
    target = dict(target_vertices=len(V)) if mode == "uniform" else {}
    Vr, Fr, _ = core.remesh(V, F, mode=mode, **target)
    Vo, Fo, _, report = core.segment_remesh(Vs, Fs, Ls, mode=mode, return_report=True,
                                     **target)
    if mode == "uniform":
        assert abs(len(Vo) - len(Vr)) <= 0.05 * len(Vr)
    assert report["small_angles"]["quality_moves"] > 0
    assert report["small_angles"]["bad_after"] == 0 and report["small_angles"]["wide_after"] == 0
    assert core.quality(Vo, Fo)["q_avg"] >= core.quality(Vr, Fr)["q_avg"]


def test_creases_are_kept_by_default_in_the_pipeline():
    """fandisk's sharp creases: with the default crease angle the uniform pipeline keeps them as
    constrained lines and stays within 0.3%; with creases turned off (feature_angle=0) none is
    kept, and the error bound alone still holds the surface near them (phase 2's samples along
    the input's sharp edges, the repair of phase 1's misses)."""
    V, F, Vs, Fs, Ls = segmented("fandisk")
    kept = core.segment_remesh(Vs, Fs, Ls, target_vertices=len(V), return_report=True)
    cut = core.segment_remesh(Vs, Fs, Ls, target_vertices=len(V), feature_angle=0.0, return_report=True)
    assert kept[3]["constrained_edges"] > cut[3]["constrained_edges"]
    assert core.hausdorff_percent(V, F, kept[0], kept[1]) <= 0.3
    assert core.hausdorff_percent(V, F, cut[0], cut[1]) <= 0.3


def test_error_control_can_be_switched_off():
    V, F = core.read_mesh(shared_mesh("lion-head.off"))
    _, _, _, plain = core.remesh(V, F, target_vertices=len(V), max_error=float("inf"), return_report=True)
    V2, F2, _, bounded = core.remesh(V, F, target_vertices=len(V), return_report=True)
    assert plain["rar_measured_error"] == 0 and bounded["rar_measured_error"] > 0
    assert core.hausdorff_percent(V, F, V2, F2) <= 0.5


def test_lion_head_reaches_the_papers_ours_row():
    """Table 2, Lion head, "Ours": theta_min >= 30, nothing below 30, Q_min >= 0.52, Q_avg >= 0.870,
    theta_max <= 112.5, AR_max <= 1.79; and past it where the quality pass's lift of the smallest Q
    takes the worst faces: Q_min >= 0.57, theta_max <= 108, AR_max <= 1.65."""
    V, F, Vs, Fs, Ls = segmented("lion-head")
    Vo, Fo, _ = core.segment_remesh(Vs, Fs, Ls, target_vertices=len(V))
    q = core.quality(Vo, Fo)
    assert abs(len(Vo) - len(V)) <= 0.02 * len(V)
    assert q["angle_min"] >= 30.0 and q["small_angle_percent"] == 0
    assert q["q_min"] >= 0.52 and q["q_avg"] >= 0.870
    assert q["angle_max"] <= 112.5 and q["ar_max"] <= 1.79
    assert q["q_min"] >= 0.57 and q["angle_max"] <= 108 and q["ar_max"] <= 1.65
    assert core.hausdorff_percent(V, F, Vo, Fo) <= 0.3


@pytest.mark.parametrize("name", ["camel", "mannequin-devil"])
def test_quality_pass_raises_the_mean_and_keeps_the_worst_in_bounds(name):
    """Without the quality pass (quality_sweeps=0) against with it: Q_avg rises, and the worst
    faces meet the paper's "Ours" bars for lion-head (Q_min >= 0.52, AR_max <= 1.79) here too
    (the summed-Q sweeps may lower the smallest Q a little; the worst-first pass lifts it)."""
    V, F, Vs, Fs, Ls = segmented(name)
    common = dict(target_vertices=len(V))
    without = core.quality(*core.segment_remesh(Vs, Fs, Ls, quality_sweeps=0, **common)[:2])
    with_pass = core.quality(*core.segment_remesh(Vs, Fs, Ls, **common)[:2])
    assert with_pass["q_avg"] > without["q_avg"] + 0.005
    assert with_pass["q_min"] >= 0.52 and with_pass["ar_max"] <= 1.79
