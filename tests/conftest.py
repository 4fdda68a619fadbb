"""Shared pytest fixtures: the built airpilot binary and a small real results file made by it."""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope="session")
def airpilot():
    path = os.environ.get("AIRPILOT_BIN", os.path.join(ROOT, "build", "bin", "airpilot"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"no airpilot binary at {path}: build first (bash scripts/setup.sh)")
    return path


@pytest.fixture(scope="session")
def tiny_results(airpilot, tmp_path_factory):
    """tests/data/sweeps/tiny.toml run whole: 3 controllers x 2 seeds, with training."""
    out = tmp_path_factory.mktemp("tiny") / "tiny.h5"
    subprocess.run([airpilot, "sweep", os.path.join(ROOT, "tests/data/sweeps/tiny.toml"),
                    "--out", str(out), "--jobs", "2"], check=True, capture_output=True)
    return str(out)
