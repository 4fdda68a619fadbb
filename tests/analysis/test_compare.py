"""analysis/compare.py: runs paired by name, or by their place in the sweep."""
import os
import subprocess

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COMPARE = os.path.join(ROOT, "analysis", "compare.py")


def results(path, ids, speed, extra=False):
    with h5py.File(path, "w") as f:
        f.attrs["sweep_id"] = ids[0]
        for index, run_id in enumerate(ids):
            g = f.create_group(f"runs/{run_id}")
            g.attrs["index"], g.attrs["id"], g.attrs["wall_s"] = index, run_id, 1.0 + index
            g.create_dataset("speed", data=[speed, speed + index])
            if extra:
                g.create_dataset("inputs", data="0123456789abcdef models/x.xml")


def compare(*args):
    return subprocess.run(["/usr/bin/python3", COMPARE, *map(str, args)], capture_output=True,
                          text=True)


def test_runs_with_new_ids_compare_by_index_with_the_intended_differences_named(tmp_path):
    old, new, other = tmp_path / "old.h5", tmp_path / "new.h5", tmp_path / "other.h5"
    results(old, ["aa", "bb"], 0.5)
    results(new, ["cc", "dd"], 0.5, extra=True)
    results(other, ["cc", "dd"], 0.6, extra=True)
    by_name = compare(old, new)
    assert by_name.returncode == 1 and "/runs/aa: only in the first" in by_name.stdout
    unnamed = compare(old, new, "--runs-by-index")
    assert unnamed.returncode == 1 and "/runs/index 0/inputs: only in the second" in unnamed.stdout
    same = compare(old, new, "--runs-by-index", "--ignore", "wall_s", "id", "sweep_id", "inputs")
    assert same.returncode == 0 and "same data" in same.stdout, same.stdout
    changed = compare(old, other, "--runs-by-index", "--ignore", "wall_s", "id", "sweep_id",
                      "inputs")
    assert changed.returncode == 1 and "/runs/index 0/speed: values differ" in changed.stdout
