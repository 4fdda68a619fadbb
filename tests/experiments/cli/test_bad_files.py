"""One bad file, one answer: every command that reads a results file (report, report --format
csv, merge, render, sweep --resume) or a checkpoint (eval --checkpoint) refuses the same bad file
with exit 2 and the same words naming it (docs/reliability.md). Before, ReadHeader's error was
re-typed by hand in report, merge and render but not in sweep --resume (exit 1 there), and
sweep --resume had words of its own for a file HDF5 could not open."""
import os
import re
import shutil
import subprocess

import h5py
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")


def foreign(path, _):
    with h5py.File(path, "w") as f:
        f.create_dataset("x", data=[1.0, 2.0, 3.0])
        f.attrs["made_by"] = "another program"
    return f"{path} is not an airpilot results file (no format attribute"


def damaged_seal(path, results):
    data = bytearray(open(results, "rb").read())
    data[len(data) // 2] ^= 0xFF  # one byte in the middle: the seal at the end no longer matches
    open(path, "wb").write(bytes(data))
    return f"{path} is corrupt: its bytes do not match the checksum airpilot sealed it with"


def empty(path, _):
    open(path, "wb").close()
    return f"{path} is empty (0 bytes)"


def folder(path, _):
    os.mkdir(path)
    return f"{path} is not a regular file (a folder or a device)"


def results_readers(path, out):
    """(name, argv) of every command that reads `path` as a results file."""
    return [
        ("report", ["report", path]),
        ("report --format csv", ["report", path, "--format", "csv"]),
        ("merge", ["merge", path, "--out", os.path.join(out, "merged.h5")]),
        ("render", ["render", path, "--run", "controller=airpilot,seed=0",
                    "--out", os.path.join(out, "video.mp4")]),
        ("sweep --resume", ["sweep", TINY, "--out", path, "--resume", "--jobs", "1"]),
    ]


def refusal(airpilot, argv, name):
    """The one message of a refusal with exit 2 (stderr's 'airpilot CMD: invalid argument: ...')."""
    r = subprocess.run([airpilot, *argv], capture_output=True, text=True)
    assert r.returncode == 2, (name, r.returncode, r.stderr[-2000:])
    command = argv[0]
    found = re.findall(rf"^airpilot {command}: invalid argument: (.*)$", r.stderr, re.M)
    assert len(found) == 1, (name, r.stderr[-2000:])
    return found[0]


@pytest.mark.parametrize("make", [foreign, damaged_seal, empty, folder],
                         ids=["foreign", "damaged-seal", "empty", "folder"])
def test_every_command_refuses_a_bad_file_with_one_exit_code_and_one_message(
        airpilot, tiny_results, tmp_path, make):
    path = str(tmp_path / "bad.h5")
    words = make(path, tiny_results)
    out = str(tmp_path / "out")
    os.mkdir(out)
    messages = {name: refusal(airpilot, argv, name) for name, argv in results_readers(path, out)}
    assert len(set(messages.values())) == 1, messages
    message = next(iter(messages.values()))
    assert message.startswith(words), message
    # Nothing was written by a refusal, and the bad file is left as it was.
    assert os.listdir(out) == []
    assert os.path.exists(path)
    if make in (empty, folder):
        # A checkpoint-shaped case: the checkpoint reader names it in the same words.
        e = refusal(airpilot, ["eval", "--controller", "airpilot", "--episodes", "1",
                               "--checkpoint", path], "eval --checkpoint")
        assert words in e, e
