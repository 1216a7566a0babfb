"""Run pytest inside Blender:

    blender -b --factory-startup --python-exit-code 1 --python tests/blender_pytest.py -- [pytest args]

Puts <repo>/addon on sys.path and exits with pytest's own exit code (5 = no tests collected is
passed through unchanged; the caller decides what it means).
"""

import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "addon"))

import pytest  # noqa: E402

# Arguments are passed as given (relative paths are relative to the caller's directory).
args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
sys.exit(int(pytest.main(args)))
