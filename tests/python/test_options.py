"""core.RemeshOptions / core.SmallAngleOptions: fields, defaults, repr, the keyword form, and the
core's one check of each option (a ValueError naming the option and its value)."""

import math

import numpy as np
import pytest

from livewire_remesh import core


def _sphere():
    V, F = core.icosphere(2)
    return np.ascontiguousarray(V), np.ascontiguousarray(F)


def test_defaults_are_the_cores_and_show_in_repr():
    rar, angles = core.RemeshOptions(), core.SmallAngleOptions()
    assert rar.mode == "uniform" and rar.iterations == core.DEFAULT_ITERATIONS
    assert rar.max_error == 0 and rar.feature_angle_deg == 0 and rar.project is True
    assert angles.min_angle_deg == core.DEFAULT_MIN_ANGLE
    assert angles.max_angle_deg == core.DEFAULT_MAX_ANGLE
    assert angles.quality_sweeps == 10 and angles.max_passes == 100
    text = repr(rar)
    assert text.startswith("RemeshOptions(mode='uniform', ") and "iterations=10" in text
    assert repr(angles) == ("SmallAngleOptions(min_angle_deg=30.0, max_angle_deg=112.5, "
                            "max_error=0.0, max_passes=100, quality_sweeps=10)")


def test_fields_are_writable_and_constructor_takes_them():
    rar = core.RemeshOptions(mode="adaptive", iterations=3, feature_angle=45.0)
    assert (rar.mode, rar.iterations, rar.feature_angle_deg) == ("adaptive", 3, 45.0)
    rar.target_vertices = 500
    rar.max_error = float("inf")
    assert rar.target_vertices == 500 and math.isinf(rar.max_error)
    with pytest.raises(ValueError, match="RemeshOptions.mode must be 'uniform' or 'adaptive', got 'x'"):
        rar.mode = "x"
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        core.SmallAngleOptions(colour=1)


def test_options_and_keywords_give_the_same_remesh():
    V, F = _sphere()
    by_options = core.remesh(V, F, None, core.RemeshOptions(iterations=2, target_vertices=200))
    by_keywords = core.remesh(V, F, iterations=2, target_vertices=200)
    assert all(np.array_equal(a, b) for a, b in zip(by_options, by_keywords))
    # keywords override the options object; None keeps its value
    both = core.remesh(V, F, None, core.RemeshOptions(iterations=5, target_vertices=200),
                       iterations=2, tolerance=None)
    assert all(np.array_equal(a, b) for a, b in zip(both, by_keywords))


def test_segment_remesh_takes_both_phases_and_its_crease_default():
    V, F = _sphere()
    labels = (V[F].mean(axis=1)[:, 0] > 0).astype(np.int32)
    phase1 = core.RemeshOptions(iterations=2, target_vertices=300,
                                feature_angle_deg=core.DEFAULT_CREASE_ANGLE)
    phase2 = core.SmallAngleOptions(quality_sweeps=0)
    a = core.segment_remesh(V, F, labels, phase1=phase1, phase2=phase2, return_report=True)
    b = core.segment_remesh(V, F, labels, iterations=2, target_vertices=300, quality_sweeps=0,
                            return_report=True)
    assert all(np.array_equal(x, y) for x, y in zip(a[:3], b[:3]))
    assert a[3]["small_angles"]["quality_moves"] == 0
    assert set(a[3]) == set(b[3]) and "degenerate_removed" in a[3]
    with pytest.raises(TypeError, match="phase1 must be a core.RemeshOptions"):
        core.segment_remesh(V, F, labels, phase1=phase2)
    with pytest.raises(TypeError, match="unexpected keyword argument 'segment_phase'"):
        core.remesh(V, F, segment_phase=True)


BAD_RAR = [
    ("iterations", 0, "RemeshOptions.iterations must be in [1, 1000], got 0"),
    ("iterations", 1001, "RemeshOptions.iterations must be in [1, 1000], got 1001"),
    ("target_edge_length", -1.0, "RemeshOptions.target_edge_length must be positive (or 0 for the default), got -1"),
    ("target_edge_length", float("inf"), "RemeshOptions.target_edge_length must be positive (or 0 for the default), got inf"),
    ("target_vertices", -3, "RemeshOptions.target_vertices must be in [1, 2e7] (or 0 for the default), got -3"),
    ("target_vertices", 30000000, "RemeshOptions.target_vertices must be in [1, 2e7] (or 0 for the default), got 30000000"),
    ("tolerance", -0.5, "RemeshOptions.tolerance must be positive (or 0 for the default), got -0.5"),
    ("min_edge_length", float("nan"), "RemeshOptions.min_edge_length must be positive (or 0 for the default), got nan"),
    ("max_edge_length", -2.0, "RemeshOptions.max_edge_length must be positive (or 0 for the default), got -2"),
    ("max_error", -1.0, "RemeshOptions.max_error must be positive, 0 for the default or inf for none, got -1"),
    ("feature_angle_deg", 180.0, "RemeshOptions.feature_angle_deg must be in [0, 180) degrees, got 180"),
    ("feature_angle_deg", -1.0, "RemeshOptions.feature_angle_deg must be in [0, 180) degrees, got -1"),
]

BAD_ANGLES = [
    ("min_angle_deg", 0.0, "SmallAngleOptions.min_angle_deg must be in (0, 60) degrees, got 0"),
    ("min_angle_deg", 60.0, "SmallAngleOptions.min_angle_deg must be in (0, 60) degrees, got 60"),
    ("max_angle_deg", 60.0, "SmallAngleOptions.max_angle_deg must be in (60, 180] degrees, got 60"),
    ("max_angle_deg", 181.0, "SmallAngleOptions.max_angle_deg must be in (60, 180] degrees, got 181"),
    ("max_error", float("nan"), "SmallAngleOptions.max_error must be positive, 0 for the default or inf for none, got nan"),
    ("max_passes", 0, "SmallAngleOptions.max_passes must be at least 1, got 0"),
    ("quality_sweeps", 101, "SmallAngleOptions.quality_sweeps must be in [0, 100], got 101"),
    ("quality_sweeps", -1, "SmallAngleOptions.quality_sweeps must be in [0, 100], got -1"),
]


def _calls(phase, V, F, options, field, value):
    """Every way a bad option reaches the core: its validate(), the options object, a keyword,
    the pipeline."""
    if phase == "phase1":
        return (options.validate,
                lambda: core.remesh(V, F, None, options),
                lambda: core.remesh(V, F, **{field: value}),
                lambda: core.segment_remesh(V, F, phase1=options))
    return (options.validate,
            lambda: core.remove_small_angles(V, F, None, options),
            lambda: core.remove_small_angles(V, F, **{field: value}),
            lambda: core.segment_remesh(V, F, phase2=options))


BAD = [("phase1", core.RemeshOptions) + c for c in BAD_RAR] + \
    [("phase2", core.SmallAngleOptions) + c for c in BAD_ANGLES]


@pytest.mark.parametrize("phase, Options, field, value, message", BAD,
                         ids=["%s=%s" % c[2:4] for c in BAD])
def test_each_bad_option_gets_its_error(phase, Options, field, value, message):
    V, F = _sphere()
    options = Options()
    setattr(options, field, value)
    for call in _calls(phase, V, F, options, field, value):
        with pytest.raises(ValueError) as err:
            call()
        assert str(err.value) == message


def test_validate_accepts_the_defaults():
    assert core.RemeshOptions().validate() is None
    assert core.SmallAngleOptions().validate() is None


def test_min_edge_length_above_max_is_named():
    V, F = _sphere()
    with pytest.raises(ValueError, match=r"RemeshOptions.min_edge_length must be at most max_edge_length, got 0.5"):
        core.remesh(V, F, mode="adaptive", min_edge_length=0.5, max_edge_length=0.1)


def test_a_value_the_field_cannot_hold_is_a_type_error():
    V, F = _sphere()
    with pytest.raises(TypeError):
        core.remesh(V, F, target_vertices=10**12)
    with pytest.raises(TypeError):
        core.RemeshOptions(iterations="ten")
