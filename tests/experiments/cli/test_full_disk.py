"""Fault injection: every command that writes, on a real full disk (a small tmpfs, as root).

Each ends with exit 1 (no signal), names the file and the cause, leaves no temporary file, and
every file under a final name reads with h5py and equals its last good version; a sweep then
resumes to the same results as a sweep that never met a full disk (docs/reliability.md).
"""
import os
import shutil
import subprocess
import sys

import h5py
import pytest

from full_disk import assert_failed_cleanly, fill, require_root, resize, small_disk, temp_files

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
from compare import compare  # noqa: E402

TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")
SCENE = os.path.join(ROOT, "models/scenes/empty_lab.xml")


def run(*args, **kwargs):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)


@pytest.fixture(scope="module")
def twelve_runs(tmp_path_factory):
    """tiny.toml with 4 seeds (12 runs) and its results on a disk with room: the reference."""
    folder = tmp_path_factory.mktemp("reference")
    config = folder / "twelve.toml"
    config.write_text(open(TINY).read().replace("seeds = 2", "seeds = 4"))
    return config, folder


@pytest.fixture(scope="module")
def reference(airpilot, twelve_runs):
    config, folder = twelve_runs
    out = folder / "reference.h5"
    r = run(airpilot, "sweep", config, "--out", out, "--jobs", "2")
    assert r.returncode == 0, r.stderr
    return str(out)


def same_runs(path, reference, ids=None):
    with h5py.File(path, "r") as a, h5py.File(reference, "r") as b:
        ids = list(a["runs"]) if ids is None else ids
        for run_id in ids:
            assert a["runs"][run_id].attrs["status"] == "complete"
            assert compare(a["runs"][run_id], b["runs"][run_id], {"wall_s"}) == [], run_id
        return ids


def test_a_sweep_that_fills_the_disk_keeps_every_run_and_resumes(airpilot, twelve_runs,
                                                                 reference, tmp_path):
    require_root()
    config, _ = twelve_runs
    with small_disk(tmp_path, 2048) as mnt:
        out = os.path.join(mnt, "s.h5")
        r = run(airpilot, "sweep", config, "--out", out, "--jobs", "2", "--commit-interval", "0")
        parts = out + ".parts"
        assert_failed_cleanly(r, mnt, skip=(parts,))
        assert "rerun with --resume" in r.stderr
        if os.path.exists(out):  # what was committed before the disk filled: intact runs
            same_runs(out, reference)
        resize(mnt, 16384)  # space freed
        r = run(airpilot, "sweep", config, "--out", out, "--jobs", "2", "--resume")
        assert r.returncode == 0, r.stderr
        with h5py.File(reference, "r") as f:
            ids = list(f["runs"])
        assert same_runs(out, reference) == ids  # all 12, each as if the disk had never filled
        assert not os.path.exists(parts)
        assert temp_files(mnt) == []


def test_run_on_a_full_disk(airpilot, tmp_path):
    with small_disk(tmp_path, 1024) as mnt:
        fill(mnt, 40_000)
        out = os.path.join(mnt, "r.h5")
        r = run(airpilot, "run", "--set", "run.controller=px4-default", "--out", out)
        assert_failed_cleanly(r, mnt)
        assert "r.h5" in r.stderr
        assert not os.path.exists(out)


def test_mission_on_a_full_disk(airpilot, tmp_path):
    with small_disk(tmp_path, 1024) as mnt:
        fill(mnt, 40_000)
        out = os.path.join(mnt, "m.h5")
        r = run(airpilot, "mission", "--scene", SCENE, "--controller", "px4-default", "--out", out)
        assert_failed_cleanly(r, mnt)
        assert not os.path.exists(out)


def test_merge_on_a_full_disk(airpilot, tiny_shards, tmp_path):
    with small_disk(tmp_path, 1024) as mnt:
        fill(mnt, 100_000)
        out = os.path.join(mnt, "merged.h5")
        r = run(airpilot, "merge", *tiny_shards[0], "--out", out)
        assert_failed_cleanly(r, mnt)
        assert not os.path.exists(out)


def test_train_on_a_full_disk_keeps_the_last_good_checkpoint(airpilot, tmp_path):
    args = ["--timesteps", "8192", "--set", "ppo.n_steps=1024", "--set",
            "train.checkpoint_interval=1024", "--set", "train.eval_episodes=1"]
    roomy = tmp_path / "roomy"
    r = run(airpilot, "train", *args, "--out", roomy)
    assert r.returncode == 0, r.stderr
    size = os.path.getsize(roomy / "checkpoint.ckpt")
    with small_disk(tmp_path, 1024) as mnt:
        fill(mnt, int(1.5 * size))  # the first checkpoint fits, its replacement does not
        out = os.path.join(mnt, "train")
        r = run(airpilot, "train", *args, "--out", out)
        assert_failed_cleanly(r, mnt)
        assert "checkpoint.ckpt" in r.stderr
        assert not os.path.exists(os.path.join(out, "final.ckpt"))
        kept = os.path.join(out, "checkpoint.ckpt")
        e = run(airpilot, "eval", "--controller", "airpilot", "--checkpoint", kept,
                "--episodes", "1")
        assert e.returncode == 0, e.stderr  # the last good checkpoint, whole and loadable
        # It resumes once there is room, to the policy the roomy run trained.
        resize(mnt, 8192)
        r = run(airpilot, "train", "--resume", "--out", out)
        assert r.returncode == 0, r.stderr
        policies = [run(airpilot, "eval", "--controller", "airpilot", "--episodes", "2",
                        "--checkpoint", os.path.join(folder, "final.ckpt")).stdout
                    .split("\n", 1)[1]  # the metrics, below the line that gives the wall time
                    for folder in (out, roomy)]
        assert policies[0] == policies[1] and "legs 2" in policies[0]


def test_render_on_a_full_disk(airpilot, tmp_path):
    results = tmp_path / "r.h5"
    r = run(airpilot, "run", "--set", "run.controller=px4-default", "--out", results)
    assert r.returncode == 0, r.stderr
    with h5py.File(results, "r") as f:
        run_id = list(f["runs"])[0]
    with small_disk(tmp_path, 1024) as mnt:
        fill(mnt, 30_000)
        video = os.path.join(mnt, "v.mp4")
        small = ["--set", "render.width=320", "--set", "render.height=240"]
        r = run(airpilot, "render", results, "--run", run_id, "--out", video, *small)
        assert r.returncode == 1, r.stderr
        assert "No space left on device" in r.stderr
        assert not os.path.exists(video) and temp_files(mnt) == []
        frames = os.path.join(mnt, "frames")
        r = run(airpilot, "render", results, "--run", run_id, "--frames", frames, *small)
        assert r.returncode == 1, r.stderr
        assert temp_files(mnt) == []  # the frames written are whole; the one that failed is gone
