"""The airpilot package from the build (AIRPILOT_PYTHON, set by ctest, else build/python) and,
where ../shared/pydeps exists, Gymnasium 0.29.1 and Stable-Baselines3 2.2.1 from it."""
import os
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PACKAGE = os.environ.get("AIRPILOT_PYTHON", os.path.join(ROOT, "build", "python"))
PYDEPS = os.path.abspath(os.path.join(ROOT, "..", "shared", "pydeps"))
sys.path.insert(0, PACKAGE)
if os.path.isdir(PYDEPS):
    sys.path.insert(1, PYDEPS)
