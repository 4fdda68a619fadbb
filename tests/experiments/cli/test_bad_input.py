"""Hostile input the commands must refuse or report, losing nothing (docs/reliability.md):
a diverging training, a NaN checkpoint, two writers on one output, a results path that is no
HDF5 file."""
import os
import struct
import subprocess
import time
import zlib

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")

# A legitimate but unstable PPO set-up: a huge entropy bonus at a learning rate of 1 drives the
# log-std up until the Gaussian's density overflows, within the second update.
DIVERGING = ["--set", "ppo.learning_rate=1", "--set", "ppo.ent_coef=10", "--set",
             "ppo.log_std_init=5", "--set", "ppo.max_grad_norm=1000000"]
SMALL = ["--set", "ppo.n_steps=1024", "--set", "train.eval_episodes=1"]


def run(*args, **kwargs):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)


def test_a_diverging_training_stops_and_keeps_its_last_good_checkpoint(airpilot, tmp_path):
    out = tmp_path / "train"
    r = run(airpilot, "train", "--timesteps", "8192", *SMALL, *DIVERGING,
            "--set", "train.checkpoint_interval=1024", "--out", out)
    assert r.returncode == 1, r.stderr
    assert "training diverged at 2048 timesteps" in r.stderr, r.stderr
    assert "no longer finite" in r.stderr and "checkpoint.ckpt at 1024 timesteps" in r.stderr
    assert sorted(os.listdir(out)) == ["checkpoint.ckpt"]  # no final.ckpt, no temporary file
    e = run(airpilot, "eval", "--controller", "airpilot", "--episodes", "1", "--checkpoint",
            out / "checkpoint.ckpt")
    assert e.returncode == 0, e.stderr  # the last good one: finite and loadable


def nan_checkpoint(source, target):
    """`source` with one network weight set to NaN and its CRC-32 made to match again."""
    data = bytearray(open(source, "rb").read())
    weights = data.index(b"NETW") + 4 + 8
    data[weights:weights + 4] = struct.pack("<f", float("nan"))
    data[-4:] = struct.pack("<I", zlib.crc32(bytes(data[:-4])))
    open(target, "wb").write(bytes(data))


def test_a_nan_checkpoint_is_refused_by_eval_and_resume(airpilot, tmp_path):
    out = tmp_path / "train"
    r = run(airpilot, "train", "--timesteps", "1024", *SMALL, "--out", out)
    assert r.returncode == 0, r.stderr
    bad = tmp_path / "nan.ckpt"
    nan_checkpoint(out / "final.ckpt", bad)
    e = run(airpilot, "eval", "--controller", "airpilot", "--checkpoint", bad)
    assert e.returncode == 2, e.stderr
    assert "nan.ckpt" in e.stderr and "non-finite network parameters" in e.stderr, e.stderr
    nan_checkpoint(out / "checkpoint.ckpt", out / "checkpoint.ckpt")
    before = open(out / "checkpoint.ckpt", "rb").read()
    r = run(airpilot, "train", "--resume", "--out", out)
    assert r.returncode == 2, r.stderr
    assert "non-finite" in r.stderr
    assert open(out / "checkpoint.ckpt", "rb").read() == before  # nothing written over it


def wait_for(path, proc, seconds=120):
    deadline = time.monotonic() + seconds
    while not os.path.exists(path):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.02)


def test_two_resumes_of_one_sweep_do_not_run_at_once(airpilot, tmp_path):
    out = tmp_path / "s.h5"
    first = subprocess.Popen([airpilot, "sweep", TINY, "--out", str(out), "--jobs", "1",
                              "--resume", "--set", "train.timesteps=8192"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(str(out) + ".parts", first)  # the first holds the lock by now
        second = run(airpilot, "sweep", TINY, "--out", out, "--jobs", "1", "--resume",
                     "--set", "train.timesteps=8192")
        assert second.returncode == 2, second.stderr
        assert f"airpilot sweep (PID {first.pid})" in second.stderr, second.stderr
        for command in (["merge", out, "--out", out],
                        ["run", "--set", "run.controller=px4-default", "--out", out]):
            r = run(airpilot, *command)
            assert r.returncode == 2 and f"PID {first.pid}" in r.stderr, r.stderr
    finally:
        _, err = first.communicate(timeout=600)
    assert first.returncode == 0, err  # the first sweep was not disturbed: every run complete
    assert "6 of 6 runs complete, 0 failed" in err
    assert not os.path.exists(str(out) + ".lock")


def test_a_path_that_is_no_hdf5_file_is_refused_naming_what_it_is(airpilot, tmp_path, tiny_shards):
    (tmp_path / "empty.h5").write_bytes(b"")
    (tmp_path / "text.h5").write_text("not hdf5\n")
    cases = {str(tmp_path / "none.h5"): "no such file", str(tmp_path): "is not a regular file",
             "/dev/null": "is not a regular file", str(tmp_path / "empty.h5"): "is empty (0 bytes)",
             str(tmp_path / "text.h5"): "is not an HDF5 file"}
    shard = tiny_shards[0][0]  # a good shard beside the bad one
    for path, what in cases.items():
        for args in (["report", path], ["merge", path, shard, "--out", tmp_path / "m.h5"],
                     ["render", path, "--run", "0", "--out", tmp_path / "v.mp4"]):
            r = run(airpilot, *args)
            assert r.returncode == 2, (args, r.stderr)
            assert path in r.stderr and what in r.stderr, (args, r.stderr)
            assert "Traceback" not in r.stderr and "HDF5-DIAG" not in r.stderr, r.stderr
        assert not (tmp_path / "m.h5").exists() and not (tmp_path / "v.mp4").exists()
