"""Access to the native core (``core.py`` + ``_native*.so`` from the core team). No bpy here.

The add-on never replaces a missing native stage by Python code: it asks ``available()`` and
reports the stage as unavailable.
"""

import importlib

# Native functions needed by each stage of the add-on.
STAGES = {
    "read": ("read_mesh",),
    "write": ("write_mesh",),
    "check": ("check_mesh",),
    "quality": ("quality",),
    "hausdorff": ("hausdorff_percent",),
    "closest_faces": ("closest_faces",),
    "face_min_angles": ("face_min_angles",),
    "trace": ("LiveWire",),
    "segment": ("segment",),
    "remesh": ("remesh",),
}

_core = None
_error = None


class StageUnavailable(RuntimeError):
    """A native stage the add-on needs is not in this build of the core."""


def get_core():
    """The ``core`` module, or None when it cannot be imported (see ``import_error()``)."""
    global _core, _error
    if _core is None and _error is None:
        try:
            _core = importlib.import_module(__package__ + ".core")
        except Exception as exc:  # ImportError, or a broken .so (OSError, ...)
            _error = "native core not importable: %s: %s" % (type(exc).__name__, exc)
    return _core


def import_error():
    get_core()
    return _error


def available(stage):
    core = get_core()
    return core is not None and all(hasattr(core, name) for name in STAGES[stage])


def unavailable_reason(stage):
    """Human-readable reason why ``stage`` cannot run, or None when it can."""
    core = get_core()
    if core is None:
        return "%s stage unavailable (%s)" % (stage, _error)
    missing = [n for n in STAGES[stage] if not hasattr(core, n)]
    if missing:
        return "%s stage unavailable: the native core has no %s yet" % (
            stage, ", ".join("core." + n for n in missing))
    return None


def require(stage):
    """The core module, or StageUnavailable naming the missing function."""
    reason = unavailable_reason(stage)
    if reason:
        raise StageUnavailable(reason)
    return get_core()


def status():
    """{stage: True/False} for every stage."""
    return {stage: available(stage) for stage in STAGES}
