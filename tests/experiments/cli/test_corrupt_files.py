"""Corruption fuzz: 200 random byte flips each of a results file, a sweep shard and a checkpoint.

Every mutant must be refused with exit 2 (bad input, named) or read back equal to the original:
never a crash, never silently different data (docs/reliability.md).
"""
import os
import random
import subprocess
import sys

import h5py
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
from compare import compare  # noqa: E402

MUTANTS = 200


def run(*args):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True)


def mutants(path, folder, seed):
    """(offset, mutant path) for MUTANTS single-byte flips at random offsets of `path`."""
    data = open(path, "rb").read()
    rng = random.Random(seed)
    for i in range(MUTANTS):
        offset = rng.randrange(len(data))
        mutant = bytearray(data)
        mutant[offset] ^= rng.randrange(1, 256)
        out = os.path.join(folder, f"mutant{i}" + os.path.splitext(path)[1])
        with open(out, "wb") as f:
            f.write(mutant)
        yield offset, out


def same_file(a, b):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        return compare(fa, fb, set()) == []


def check(result, offset, accepted, refused):
    """Exit 2, or exit 0 with the original's data; anything else fails the test."""
    assert result.returncode in (0, 2), (offset, result.returncode, result.stderr[-1500:])
    if result.returncode == 2:
        refused.append(offset)
    else:
        accepted.append(offset)


def test_a_damaged_results_file_is_refused_or_reads_back_equal(airpilot, tiny_shards, tmp_path):
    _, original = tiny_shards
    expected = run(airpilot, "report", original)
    assert expected.returncode == 0, expected.stderr
    accepted, refused = [], []
    for offset, mutant in mutants(original, tmp_path, seed=1):
        r = run(airpilot, "report", mutant)
        check(r, offset, accepted, refused)
        if r.returncode == 0:
            assert r.stdout.replace(mutant, original) == expected.stdout, offset
            assert same_file(mutant, original), offset
        else:
            assert "mutant" in r.stderr and "corrupt" in r.stderr, r.stderr
        os.remove(mutant)
    assert len(refused) >= MUTANTS * 0.9, (len(accepted), accepted)  # only the seal's magic is free


def test_a_damaged_shard_is_refused_by_merge_or_merges_equal(airpilot, tiny_shards, tmp_path):
    (first, second), original = tiny_shards
    accepted, refused = [], []
    for offset, mutant in mutants(first, tmp_path, seed=2):
        out = os.path.join(tmp_path, "merged.h5")
        r = run(airpilot, "merge", mutant, second, "--out", out)
        check(r, offset, accepted, refused)
        if r.returncode == 0:
            assert same_file(out, original), offset
            os.remove(out)
        else:
            assert not os.path.exists(out), offset  # nothing half-merged
        os.remove(mutant)
    assert len(refused) >= MUTANTS * 0.9, (len(accepted), accepted)


def test_a_damaged_checkpoint_is_refused(airpilot, tmp_path):
    trained = tmp_path / "trained"
    r = run(airpilot, "train", "--timesteps", "1024", "--set", "ppo.n_steps=1024", "--set",
            "train.eval_episodes=1", "--out", trained)
    assert r.returncode == 0, r.stderr
    original = str(trained / "final.ckpt")
    eval_args = ["eval", "--controller", "airpilot", "--episodes", "1", "--checkpoint"]
    expected = run(airpilot, *eval_args, original)
    assert expected.returncode == 0, expected.stderr
    accepted, refused = [], []
    for offset, mutant in mutants(original, tmp_path, seed=3):
        r = run(airpilot, *eval_args, mutant)
        check(r, offset, accepted, refused)
        if r.returncode == 0:
            assert r.stdout == expected.stdout, offset
        else:
            assert "mutant" in r.stderr, r.stderr
        os.remove(mutant)
    assert refused and not accepted, accepted  # the CRC-32 covers every byte
