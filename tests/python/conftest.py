"""Puts the add-on package (with the built native module) on sys.path for the tests."""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# LWR_ADDON_DIR lets the sanitizer run load its own build of the module.
sys.path.insert(0, os.environ.get("LWR_ADDON_DIR", os.path.join(ROOT, "addon")))
