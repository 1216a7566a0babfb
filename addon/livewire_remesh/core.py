"""The native core, and the one place that knows how it is loaded.

Everything geometric lives in the compiled module ``_native`` (built from ``native/`` by CMake into
this folder). The package may carry one module per Python version (``_native.cpython-311-...so``,
``-313-``, ``-314-``): Python loads the one whose ABI tag matches its own. This module imports
without Blender, so ``from livewire_remesh import core`` works in any such Python with numpy.
"""

import glob
import os
import re
import sys


def _missing_module_message(error):
    here = os.path.dirname(os.path.abspath(__file__))
    built = sorted({(int(m.group(1)), int(m.group(2)))
                    for f in glob.glob(os.path.join(here, "_native.*.so"))
                    for m in [re.search(r"\.cpython-(\d)(\d+)-", os.path.basename(f))] if m})
    running = "%d.%d" % sys.version_info[:2]
    if tuple(sys.version_info[:2]) in built:
        return "livewire_remesh: the compiled module for Python %s does not load: %s" % (
            running, error)
    if not built:
        return ("livewire_remesh: the compiled module '_native' is missing; build it with "
                "'cmake -S . -B build && cmake --build build' (see README.md)")
    return ("livewire_remesh: the compiled module '_native' was not built for this Blender's "
            "Python %s; this package supports Python %s"
            % (running, ", ".join("%d.%d" % v for v in built)))


try:
    from . import _native
except ImportError as error:
    raise ImportError(_missing_module_message(error)) from error

from ._native import *  # noqa: E402,F401,F403  (the public API is the native module's)

__all__ = [name for name in dir(_native) if not name.startswith("_")]
