"""The training store seen from `airpilot sweep`: a run continued from another run's snapshot is
the run trained alone, to the bit, so a sweep's numbers do not depend on the order of its budget
axis (experiments/sweep/training_store.cc, docs/experiments.md)."""
import os
import subprocess
import sys

import h5py

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
BUDGETS = os.path.join(ROOT, "tests/data/sweeps/budgets.toml")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
from compare import compare  # noqa: E402


def sweep(airpilot, config, out, *extra):
    r = subprocess.run([airpilot, "sweep", config, "--out", out, "--jobs", "1", *extra],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def reversed_budgets(tmp_path):
    """budgets.toml with its budget axis the other way round: [4096, 2048]."""
    path = tmp_path / "reversed.toml"
    path.write_text(f'base = "{BUDGETS}"\n\n[sweep.axes]\n"train.timesteps" = [4096, 2048]\n')
    return str(path)


def same_runs(a, b):
    """Every dataset and attribute of every run's group equal, bit for bit (NaN = NaN), but the
    wall time and the run's place in its sweep."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        assert sorted(fa["runs"]) == sorted(fb["runs"])
        for run_id in fa["runs"]:
            differences = compare(fa["runs"][run_id], fb["runs"][run_id], {"wall_s", "index"})
            assert differences == [], (run_id, differences[:10])


def test_budgets_in_either_order_give_the_same_runs(airpilot, tmp_path):
    # [2048, 4096]: the 4096 run resumes the 2048 run's snapshot; [4096, 2048]: it trains
    # alone (and the 2048 run takes its snapshot). The store's restore once put the drones back
    # 1e-16 away (mj_forward renormalised qpos), which training/legs showed.
    up, down = str(tmp_path / "up.h5"), str(tmp_path / "down.h5")
    sweep(airpilot, BUDGETS, up)
    sweep(airpilot, reversed_budgets(tmp_path), down)
    with h5py.File(up, "r") as f:
        legs = {g.attrs["id"]: g["training/legs"].attrs["rows"] for g in f["runs"].values()}
    assert max(legs.values()) > 0  # legs that span the snapshot are compared
    same_runs(up, down)
