"""bench/dataset_sweep.py's corner check: which input vertices it holds the result to."""

import os
import sys

import numpy as np

from livewire_remesh import core

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "bench"))
import dataset_sweep as sweep  # noqa: E402


def sheet(n=4):
    """A flat n x n grid of squares, each cut into two triangles, in z = 0."""
    V = np.array([(x, y, 0.0) for y in range(n + 1) for x in range(n + 1)], dtype=np.float64)
    F = []
    for y in range(n):
        for x in range(n):
            a = y * (n + 1) + x
            F += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    return V, np.array(F, dtype=np.int64)


def test_a_sheet_has_its_four_border_corners_and_no_other():
    V, F = sheet()
    turns, corners, tips = sweep.input_corners(V, F, 80.0, 30.0)
    assert sorted(map(tuple, V[turns][:, :2])) == [(0, 0), (0, 4), (4, 0), (4, 4)]
    assert len(corners) == 0 and len(tips) == 0


def test_a_border_tip_sharper_than_the_minimum_angle_is_a_tip():
    V = np.array([(0, 0, 0), (1, 0, 0), (1, 0.2, 0), (0, 1, 0)], dtype=np.float64)
    F = np.array([(0, 1, 2), (0, 2, 3)], dtype=np.int64)   # the tip at 1: 90 degrees, at 0: 90
    V[1] = (4, 0, 0)                                       # now 1's angle is under 14 degrees
    turns, corners, tips = sweep.input_corners(V, F, 80.0, 30.0)
    assert list(tips) == [1] and 1 in turns


def test_a_sector_between_creases_sharper_than_the_minimum_angle_is_a_tip():
    # CGAL's pyramid: four creases meet at the apex, each face between two of them 27.3 degrees.
    V = np.array([(-1, -0.5, -0.5), (-1, -0.5, 0.5), (-1, 0.5, 0.5), (-1, 0.5, -0.5), (1, 0, 0)],
                 dtype=np.float64)
    F = np.array([(1, 0, 4), (2, 1, 4), (3, 2, 4), (0, 3, 4), (0, 1, 2), (0, 2, 3)], dtype=np.int64)
    assert list(sweep.input_corners(V, F, 80.0, 30.0)[2]) == [4]
    assert len(sweep.input_corners(V, F, 80.0, 25.0)[2]) == 0   # 27.3 is not under 25
    assert len(sweep.input_corners(V, F, 89.0, 30.0)[2]) == 0   # no creases: the apex's fan is 109 degrees


def test_a_box_has_its_eight_corners_and_no_border():
    V, F = (np.asarray(x) for x in core.box(2))
    V, F = V.astype(np.float64), F.astype(np.int64)
    turns, corners, tips = sweep.input_corners(V, F, 80.0, 30.0)
    assert len(turns) == 0 and len(tips) == 0
    assert len(corners) == 8 and (np.abs(V[corners]) == np.abs(V).max(axis=0)).all()


def test_surface_distance_is_to_the_nearest_point_of_the_triangle():
    V, F = sheet(1)
    P = np.array([(0.5, 0.25, 2.0), (3.0, 0.5, 0.0), (-1.0, -1.0, 0.0)])
    d = sweep.surface_distance(P, V, F)
    assert np.allclose(d, [2.0, 2.0, np.sqrt(2.0)])
    assert np.allclose(sweep.nearest_vertex_distance(P, V), [np.sqrt(4 + 0.25 + 0.0625), np.sqrt(4 + 0.25), np.sqrt(2)])


def cone_fan(half_angle_deg, turn_deg, faces=4):
    """A border vertex 0 whose faces fan over a cone of the given half angle, turning by turn_deg
    about its axis: at 90 degrees a flat wedge, narrower a sheet's tip that rolls up."""
    a, phi = np.radians(half_angle_deg), np.radians(np.linspace(0, turn_deg, faces + 1))
    ring = np.stack([np.sin(a) * np.cos(phi), np.sin(a) * np.sin(phi), np.full_like(phi, np.cos(a))], 1)
    V = np.vstack([np.zeros((1, 3)), ring])
    F = np.array([(0, k + 1, k + 2) for k in range(faces)], dtype=np.int64)
    return V, F


def test_a_rolled_border_tip_opens_less_than_its_angle_sum():
    import border_tips

    V, F = cone_fan(15, 270)
    angle_sum = sweep.corner_angles(V, F)[:, 0].sum()
    opening, split, reach = border_tips.reach(V, F, 0, border_tips.border_neighbours(F, len(V))[0], angle_sum)
    assert angle_sum > 60 and opening < 22 and split < 28 and reach < 30   # no result keeping 0 reaches 30
    V, F = cone_fan(90, 66)
    angle_sum = sweep.corner_angles(V, F)[:, 0].sum()
    opening, split, reach = border_tips.reach(V, F, 0, border_tips.border_neighbours(F, len(V))[0], angle_sum)
    assert np.isclose(opening, 66) and np.isclose(split, 33, atol=0.1) and np.isclose(reach, 66)


def test_the_summary_names_a_failing_result_that_printed_no_warning():
    def row(mesh, theta, hausdorff, warnings):
        return {"mesh": mesh, "status": "ok", "faces": 100, "seconds": 1.0, "theta_min": theta,
                "hausdorff": hausdorff, "bound_met": True, "warnings": warnings, "turns": None}
    rows = [row("good", 31.0, 0.1, 0), row("said", 20.0, 0.1, 1), row("silent", 20.0, 0.1, 0)]
    line = sweep.summary(rows)
    assert "1 of 3 results" in line
    assert "1 of the rest without a WARNING (silent)" in line


def test_the_summary_counts_a_result_out_when_its_dense_hausdorff_misses():
    def row(mesh, hausdorff, dense):
        return {"mesh": mesh, "status": "ok", "faces": 100, "seconds": 1.0, "theta_min": 31.0,
                "hausdorff": hausdorff, "dense": dense, "bound": 0.2, "bound_met": True,
                "warnings": 0, "turns": None}
    line = sweep.summary([row("good", 0.15, 0.19), row("low", 0.25, 0.37), row("over", 0.19, 0.21)])
    assert "3 of 3 results" in line
    assert "with the dense Hausdorff: 2 (and 0 more but at tips) (over 0.3 %: low), the bound missed on 2" in line
