"""`airpilot worker`, the sweep's child that runs several runs in turn: each job line gives one
run, which writes the same results file as `airpilot run` would, its stderr in its own log, and
ends with 'worker finished CODE'; bad jobs are refused without ending the worker; a run that
renders ends the worker (a process keeps its first GL backend); a sweep starts one worker per job,
not one process per run."""
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
COMPARE = os.path.join(ROOT, "analysis/compare.py")
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")


def write_config(path, controller, seed, extra=""):
    path.write_text(f'[run]\ncontroller = "{controller}"\nseed = {seed}\n'
                    "[evaluation]\nepisodes = 2\ntrajectories = 1\n" + extra)
    return str(path)


def job(tmp_path, name, config):
    return {"file": config, "out": str(tmp_path / f"{name}.h5"),
            "work_dir": str(tmp_path / f"{name}.work"), "log": str(tmp_path / f"{name}.log"),
            "folder": str(tmp_path)}


def line(j):
    """The worker's job format: five NUL-terminated paths."""
    return "".join(j[k] + "\0" for k in ("file", "out", "work_dir", "log", "folder"))


def run_worker(airpilot, lines, tmp_path):
    return subprocess.run([airpilot, "worker", "--threads", "1", "--videos-dir",
                           str(tmp_path / "videos")], input="".join(lines), capture_output=True,
                          text=True, timeout=300)


def finished_codes(stdout):
    return [int(l.split()[2]) for l in stdout.splitlines() if l.startswith("worker finished")]


def test_runs_each_job_as_airpilot_run_would(airpilot, tmp_path):
    a = job(tmp_path, "a", write_config(tmp_path / "a.toml", "px4-default", 3))
    b = job(tmp_path, "b", write_config(tmp_path / "b.toml", "fixed-pid", 4))
    r = run_worker(airpilot, [line(a), line(b)], tmp_path)
    assert r.returncode == 0, r.stderr
    assert finished_codes(r.stdout) == [0, 0]
    assert "progress evaluate" in r.stdout
    for name, j in (("a", a), ("b", b)):
        alone = str(tmp_path / f"{name}_alone.h5")
        subprocess.run([airpilot, "run", j["file"], "--out", alone, "--threads", "1"], check=True,
                       capture_output=True)
        same = subprocess.run([sys.executable, COMPARE, alone, j["out"]], capture_output=True,
                              text=True)
        assert same.returncode == 0, same.stdout


def test_a_failing_run_and_a_bad_job_do_not_end_the_worker(airpilot, tmp_path):
    bad_config = job(tmp_path, "bad", write_config(tmp_path / "bad.toml", "px4-default", 1,
                                                   "[ppo]\nlearning_rate = -1\n"))
    good = job(tmp_path, "good", write_config(tmp_path / "good.toml", "px4-default", 2))
    r = run_worker(airpilot, ["x\0\0\0\0\0", line(bad_config), line(good), "partial\0"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert finished_codes(r.stdout) == [2, 2, 0]  # the partial job at the end is no job
    assert "a job needs five non-empty paths" in r.stderr
    # The run's own error went to its log, not to the worker's stderr.
    assert "ppo.learning_rate" in open(bad_config["log"]).read()
    assert "ppo.learning_rate" not in r.stderr
    assert not os.path.exists(bad_config["out"]) and os.path.exists(good["out"])


def test_a_run_that_renders_ends_the_worker(airpilot, tmp_path):
    render = "[render]\nvideos = 1\nwidth = 64\nheight = 48\nfps = 5\n"
    first = job(tmp_path, "first", write_config(tmp_path / "first.toml", "px4-default", 1, render))
    second = job(tmp_path, "second", write_config(tmp_path / "second.toml", "px4-default", 2))
    r = run_worker(airpilot, [line(first), line(second)], tmp_path)
    assert r.returncode == 0, r.stderr
    assert finished_codes(r.stdout) == [0]  # the second job was left for a fresh worker
    assert os.path.exists(first["out"]) and not os.path.exists(second["out"])
    assert any(f.endswith(".mp4") for f in os.listdir(tmp_path / "videos"))


def test_a_sweep_starts_one_worker_per_job(airpilot, tmp_path):
    out = str(tmp_path / "s.h5")
    r = subprocess.run([airpilot, "sweep", TINY, "--out", out, "--jobs", "1", "--log-level",
                        "debug"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    log = open(out + ".log").read()
    assert log.count("] worker ") == 1 and log.count(" complete") >= 6


def test_runs_handed_to_a_worker_that_ends_go_to_the_next(airpilot, tmp_path):
    # Each run renders, so each worker ends after one run with the next run already handed to
    # it: that run must start in a fresh worker, not be lost or marked failed.
    sweep = tmp_path / "render.toml"
    sweep.write_text('[run]\ncontroller = "px4-default"\n[evaluation]\nepisodes = 1\n'
                     "trajectories = 1\n[render]\nvideos = 1\nwidth = 64\nheight = 48\nfps = 5\n"
                     '[sweep]\nname = "render"\nseeds = 3\n')
    out = str(tmp_path / "r.h5")
    r = subprocess.run([airpilot, "sweep", str(sweep), "--out", out, "--jobs", "1",
                        "--log-level", "debug"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    log = open(out + ".log").read()
    assert log.count("] worker ") == 3 and "3 of 3 runs complete, 0 failed" in log
    assert len([f for f in os.listdir(out + ".videos") if f.endswith(".mp4")]) == 3
