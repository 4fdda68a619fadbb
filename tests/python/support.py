"""Where things are for the Python tests, and skipping where Gymnasium or SB3 are missing: the
package from the build (AIRPILOT_PYTHON, set by ctest, else build/python), the command
(AIRPILOT_BIN, else build/bin/airpilot), and Gymnasium 0.29.1 + SB3 2.2.1 from AIRPILOT_PYDEPS,
else ../shared/pydeps beside the checkout."""
import os

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PACKAGE = os.environ.get("AIRPILOT_PYTHON", os.path.join(ROOT, "build", "python"))
AIRPILOT = os.environ.get("AIRPILOT_BIN", os.path.join(ROOT, "build", "bin", "airpilot"))
PYDEPS = os.environ.get("AIRPILOT_PYDEPS",
                        os.path.abspath(os.path.join(ROOT, "..", "shared", "pydeps")))

NO_PYDEPS = ("Gymnasium/Stable-Baselines3 not found (../shared/pydeps is absent): "
             "pip install gymnasium==0.29.1 stable-baselines3==2.2.1 brings them")


def import_or_skip(name):
    try:
        return __import__(name, fromlist=["_"])
    except ImportError:
        pytest.skip(NO_PYDEPS)
