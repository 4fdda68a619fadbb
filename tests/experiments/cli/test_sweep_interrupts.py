"""`airpilot sweep` under kills: a killed child run is marked failed and the rest go on; a
killed sweep leaves a readable file; --resume then ends with the same data as an uninterrupted
sweep (analysis/compare.py, wall_s aside)."""
import os
import signal
import subprocess
import sys
import time

import h5py
import pytest

# tests/experiments/cli/ -> the repository root
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")
COMPARE = os.path.join(ROOT, "analysis/compare.py")


def children(pid):
    """Pids and command lines of the `airpilot worker` children of pid (each runs several runs in
    turn)."""
    out = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmd = f.read().split(b"\0")
        except (OSError, IndexError, ValueError):
            continue
        if ppid == pid and len(cmd) > 1 and cmd[1] == b"worker":
            out.append((int(entry), cmd))
    return out


def current_run_config(pid):
    """The resolved config of the run a worker is flying: its stderr is that run's log,
    PARTS/<id>.log, beside PARTS/<id>.toml; None between runs."""
    try:
        log = os.readlink(f"/proc/{pid}/fd/2")
        with open(log[: -len(".log")] + ".toml") as f:
            return f.read() if log.endswith(".log") else None
    except OSError:
        return None


def processes_mentioning(text):
    found = []
    for entry in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                if text.encode() in f.read():
                    found.append(int(entry))
        except OSError:
            continue
    return found


def wait_for(predicate, timeout=120):
    end = time.time() + timeout
    while time.time() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    pytest.fail("timed out")


def same_data(a, b):
    r = subprocess.run([sys.executable, COMPARE, a, b], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout


# Longer trainings than the tiny sweep's (whose runs take a fraction of a second), so that a kill
# aimed at a run in flight finds it however loaded the machine is.
SLOW = ["--set", "train.timesteps=8192"]


@pytest.fixture(scope="module")
def slow_results(airpilot, tmp_path_factory):
    """The tiny sweep with SLOW trainings, run whole: the reference of the kill tests."""
    out = str(tmp_path_factory.mktemp("slow") / "slow.h5")
    subprocess.run([airpilot, "sweep", TINY, "--out", out, "--jobs", "2", *SLOW], check=True,
                   capture_output=True)
    return out


def statuses(path):
    with h5py.File(path, "r") as f:
        return {k: g.attrs["status"] for k, g in f["runs"].items()}


def test_killed_child_is_marked_failed_and_resume_completes(airpilot, slow_results, tmp_path):
    out = str(tmp_path / "r.h5")
    sweep = subprocess.Popen([airpilot, "sweep", TINY, "--out", out, "--jobs", "1", *SLOW],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # The last run trains: kill it while it runs.
    def airpilot_child():
        for pid, _ in children(sweep.pid):
            config = current_run_config(pid) or ""
            if 'controller = "airpilot"' in config and "seed = 1" in config:
                return pid
        return None
    victim = wait_for(airpilot_child)
    os.kill(victim, signal.SIGKILL)
    _, err = sweep.communicate(timeout=300)
    assert sweep.returncode == 1
    assert b"failed" in err and b"killed by signal 9" in err
    s = statuses(out)
    assert sorted(s.values()).count(b"failed" if isinstance(next(iter(s.values())), bytes) else "failed") == 1
    assert sum(1 for v in s.values() if v in ("complete", b"complete")) == 5
    with h5py.File(out, "r") as f:
        failed = [g for g in f["runs"].values() if g.attrs["status"] == "failed"][0]
        assert "killed by signal 9" in failed.attrs["error"]
        assert "evaluation" not in failed  # no data from a run that did not finish
    r = subprocess.run([airpilot, "sweep", TINY, "--out", out, "--resume", *SLOW],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "5 of 6 runs already complete" in r.stderr
    same_data(out, slow_results)
    assert not os.path.exists(out + ".parts")


def test_killed_sweep_leaves_a_readable_file_and_resumes(airpilot, slow_results, tmp_path):
    slow = SLOW
    out = str(tmp_path / "r.h5")
    sweep = subprocess.Popen([airpilot, "sweep", TINY, "--out", out, "--jobs", "1",
                              "--commit-interval", "0", *slow],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # Kill it once some runs are committed and one is in flight.
    def committed():
        if not os.path.exists(out):
            return False
        try:
            return len(statuses(out)) >= 2 and children(sweep.pid)
        except OSError:  # mid-rename on some filesystems
            return False
    wait_for(committed)
    os.kill(sweep.pid, signal.SIGKILL)
    sweep.wait()
    before = statuses(out)  # readable, every committed run complete
    assert 2 <= len(before) < 6 and all(v in ("complete", b"complete") for v in before.values())
    # Its children die with it (no orphan may race the resumed sweep).
    wait_for(lambda: not processes_mentioning(str(tmp_path)), 30)
    refused = subprocess.run([airpilot, "sweep", TINY, "--out", out, *slow], capture_output=True,
                             text=True)
    assert refused.returncode == 2 and "--resume" in refused.stderr
    r = subprocess.run([airpilot, "sweep", TINY, "--out", out, "--resume", "--jobs", "2", *slow],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    same_data(out, slow_results)


def test_ctrl_c_stops_cleanly_keeping_completed_runs(airpilot, slow_results, tmp_path):
    out = str(tmp_path / "r.h5")
    sweep = subprocess.Popen([airpilot, "sweep", TINY, "--out", out, "--jobs", "1",
                              "--commit-interval", "0", *SLOW],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    wait_for(lambda: os.path.exists(out) and len(statuses(out)) >= 2)
    os.killpg(sweep.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole group
    _, err = sweep.communicate(timeout=60)
    assert sweep.returncode == 1
    assert b"rerun with --resume" in err
    kept = statuses(out)
    assert len(kept) >= 2 and all(v in ("complete", b"complete") for v in kept.values())
    r = subprocess.run([airpilot, "sweep", TINY, "--out", out, "--resume", *SLOW],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    same_data(out, slow_results)


def test_shards_merge_to_the_whole_sweep(airpilot, tiny_results, tmp_path):
    shards = []
    for i in range(3):
        path = str(tmp_path / f"s{i}.h5")
        subprocess.run([airpilot, "sweep", TINY, "--shard", f"{i}/3", "--out", path], check=True,
                       capture_output=True)
        shards.append(path)
    merged = str(tmp_path / "merged.h5")
    subprocess.run([airpilot, "merge", *shards, "--out", merged], check=True, capture_output=True)
    same_data(merged, tiny_results)
    # A shard of another sweep is refused, and nothing is written.
    other = str(tmp_path / "other.h5")
    subprocess.run([airpilot, "sweep", TINY, "--shard", "0/3", "--out", other, "--set",
                    "evaluation.episodes=3"], check=True, capture_output=True)
    r = subprocess.run([airpilot, "merge", shards[0], other, "--out", str(tmp_path / "bad.h5")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "another sweep" in r.stderr
    assert not os.path.exists(tmp_path / "bad.h5")
