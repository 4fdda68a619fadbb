"""`airpilot merge` with a run in two of its inputs: copies that hold the same data (all but the
run's wall_s) merge as one run; copies that differ are refused with exit 2 naming both files, the
run and the first place they differ, and nothing is written (the last argument won before)."""
import os
import shutil
import subprocess
import sys

import h5py

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
from compare import compare  # noqa: E402

SWEEP = """[run]
controller = "px4-default"
[evaluation]
episodes = 1
trajectories = 1
[sweep]
name = "twice"
seeds = 2
"""


def run(*args):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True)


def sweep(airpilot, tmp_path, name):
    config = tmp_path / "twice.toml"
    config.write_text(SWEEP)
    out = tmp_path / name
    r = run(airpilot, "sweep", config, "--out", out)
    assert r.returncode == 0, r.stderr
    return out


def unsealed_copy(path, copy):
    """A copy without airpilot's seal (the 32 bytes after the HDF5 image), as another program
    writes files, so that h5py may change it and airpilot still reads it."""
    shutil.copy(path, copy)
    os.truncate(copy, os.path.getsize(copy) - 32)
    return copy


def test_identical_copies_merge_and_different_ones_are_refused(airpilot, tmp_path):
    first = sweep(airpilot, tmp_path, "first.h5")
    again = sweep(airpilot, tmp_path, "again.h5")  # the same runs again: other wall_s, same data
    with h5py.File(first) as a, h5py.File(again) as b:
        ids = sorted(a["runs"])
        assert len(ids) == 2 and sorted(b["runs"]) == ids
        assert any(a["runs"][i].attrs["wall_s"] != b["runs"][i].attrs["wall_s"] for i in ids)
    merged = tmp_path / "merged.h5"
    r = run(airpilot, "merge", first, again, "--out", merged)
    assert r.returncode == 0, r.stderr
    with h5py.File(merged) as m, h5py.File(first) as a:
        assert compare(m["runs"], a["runs"], {"wall_s"}) == []

    # One value of one run changed in a copy (as a changed model file or another machine gives).
    changed = unsealed_copy(first, tmp_path / "changed.h5")
    with h5py.File(changed, "r+") as f:
        f["runs"][ids[1]]["evaluation/returns"][0] += 1e-9
    assert run(airpilot, "report", changed).returncode == 0  # a readable file
    for order in ((again, changed), (changed, again)):
        out = tmp_path / "refused.h5"
        r = run(airpilot, "merge", *order, "--out", out)
        assert r.returncode == 2, r.stderr
        message = r.stderr
        assert f"run {ids[1]}" in message and "different data" in message, message
        assert str(order[0]) in message and str(order[1]) in message, message
        assert f"/runs/{ids[1]}/evaluation/returns" in message, message
        assert not out.exists()
        assert not [n for n in os.listdir(tmp_path) if "refused" in n]  # no temporary either
    # An attribute of the run (not its wall_s) counts too.
    seeded = unsealed_copy(first, tmp_path / "seeded.h5")
    with h5py.File(seeded, "r+") as f:
        f["runs"][ids[0]].attrs["error"] = "edited"
    r = run(airpilot, "merge", first, seeded, "--out", tmp_path / "refused.h5")
    assert r.returncode == 2 and f"/runs/{ids[0]}@error" in r.stderr, r.stderr
