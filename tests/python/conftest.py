"""The airpilot package from the build and, where they are (support.PYDEPS), Gymnasium and SB3."""
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from support import PACKAGE, PYDEPS  # noqa: E402

sys.path.insert(0, PACKAGE)
if os.path.isdir(PYDEPS):
    sys.path.insert(1, PYDEPS)
