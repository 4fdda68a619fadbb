"""The training store seen from `airpilot sweep`: a run continued from another run's snapshot is
the run trained alone, to the bit, so a sweep's numbers do not depend on the order of its budget
axis (experiments/sweep/training_store.cc, docs/experiments.md)."""
import os
import subprocess
import sys

import h5py
import pytest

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


def store_snapshot(airpilot, tmp_path, store, seed=0):
    """Trains budgets.toml's 2048 run alone into `store` (as a sweep's first run would) and returns
    its snapshot."""
    r = subprocess.run([airpilot, "run", BUDGETS, "--set", "train.timesteps=2048", "--set",
                        "run.controller=airpilot", "--set", f"run.seed={seed}", "--train-store",
                        store, "--out", str(tmp_path / f"alone{seed}.h5")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    (key,) = os.listdir(store)
    return os.path.join(store, key, "2048.ckpt")


@pytest.mark.parametrize("damage", ["flipped", "truncated", "empty", "foreign"])
def test_a_damaged_store_snapshot_is_set_aside_and_its_training_redone(airpilot, tmp_path,
                                                                       damage):
    reference = str(tmp_path / "reference.h5")
    sweep(airpilot, BUDGETS, reference)
    # A sweep stopped after its first run: the 2048 snapshot in its store, then damaged.
    out = str(tmp_path / "r.h5")
    snapshot = store_snapshot(airpilot, tmp_path, out + ".parts/train")
    data = bytearray(open(snapshot, "rb").read())
    if damage == "flipped":
        data[len(data) // 2] ^= 0x10
    elif damage == "truncated":
        data = data[: len(data) // 3]
    elif damage == "empty":
        data = b""
    else:  # a good checkpoint of another training (seed 1) under this key's name
        data = open(store_snapshot(airpilot, tmp_path, str(tmp_path / "other"), seed=1),
                    "rb").read()
    with open(snapshot, "wb") as f:
        f.write(data)

    r = sweep(airpilot, BUDGETS, out, "--resume")
    # Named in the sweep's log (and on stderr), the store file itself, not a run's copy of it.
    log = open(out + ".log").read()
    assert f"training store snapshot {snapshot} cannot be used" in log
    assert snapshot in r.stderr
    # Kept: the parts folder went with the completed sweep, the damaged bytes did not.
    key = os.path.basename(os.path.dirname(snapshot))
    kept = os.path.join(out + ".damaged", key, "2048.ckpt")
    assert open(kept, "rb").read() == bytes(data)
    assert not os.path.exists(out + ".parts")
    # Trained again from the start: the runs of a sweep that never met the damage.
    same_runs(reference, out)
