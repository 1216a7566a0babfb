"""The native core, and the one place that knows how it is loaded.

Everything geometric lives in the compiled module ``_native`` (built from ``native/`` by CMake into
this folder). This module imports without Blender, so ``from livewire_remesh import core`` works in
any Python 3.11 with numpy.
"""

try:
    from . import _native
except ImportError as error:  # pragma: no cover - only without a build
    raise ImportError(
        "livewire_remesh: the compiled module '_native' is missing or was built for another "
        "Python; build it with 'cmake -S . -B build && cmake --build build' (see README.md)"
    ) from error

from ._native import *  # noqa: E402,F401,F403  (the public API is the native module's)

__all__ = [name for name in dir(_native) if not name.startswith("_")]
