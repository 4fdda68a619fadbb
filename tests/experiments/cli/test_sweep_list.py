"""`airpilot sweep`'s bound and `--list`: a sweep's size is counted before anything is expanded,
and one past `sweep.max_runs` is refused with exit 2 naming its count and the key (the sweep of
issue 13: 3 axes of 10 values x 1000 seeds); a sweep within the bound lists every run, streamed,
then the sweep id."""
import json
import os
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")

MILLION = """[sweep]
seeds = 1000
{extra}
[sweep.axes]
"cascade.MPC_XY_P" = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
"cascade.MPC_Z_P" = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
"cascade.MPC_XY_VEL_P_ACC" = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
"""


def sweep(airpilot, *args):
    return subprocess.run([airpilot, "sweep", *args], capture_output=True, text=True)


def test_a_million_run_sweep_exits_2_with_its_count(airpilot, tmp_path):
    path = tmp_path / "million.toml"
    path.write_text(MILLION.format(extra=""))
    for args in (["--list"], ["--list", "--json"], ["--out", str(tmp_path / "million.h5")]):
        r = sweep(airpilot, str(path), *args)
        assert r.returncode == 2, (args, r.stderr)
        assert "1000000 runs, more than sweep.max_runs = 100000" in r.stderr, r.stderr
        assert str(path) in r.stderr
        assert r.stdout == "", args  # refused before a single run was listed
    assert sorted(os.listdir(tmp_path)) == ["million.toml"]  # no results file, no log


def test_a_sweep_within_the_bound_lists_every_run_then_the_id(airpilot, tmp_path):
    r = sweep(airpilot, TINY, "--list")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "sweep 'tiny': 6 runs"
    assert [int(line.split()[0]) for line in lines[1:-1]] == list(range(6))
    assert lines[-1].startswith("sweep id ")
    j = json.loads(sweep(airpilot, TINY, "--list", "--json").stdout)
    assert j["sweep"] == "tiny" and j["runs_planned"] == 6
    assert [run["index"] for run in j["runs"]] == list(range(6))
    assert [run["id"] for run in j["runs"]] == [line.split()[1] for line in lines[1:-1]]
    assert j["id"] == lines[-1].split()[-1]
    # The bound is inclusive, and a base's sweep keys carry over to the file that bases on it.
    at = tmp_path / "at.toml"
    at.write_text(f'base = "{TINY}"\n[sweep]\nmax_runs = 6\n')
    assert sweep(airpilot, str(at), "--list").returncode == 0
    below = tmp_path / "below.toml"
    below.write_text(f'base = "{TINY}"\n[sweep]\nmax_runs = 5\n')
    r = sweep(airpilot, str(below), "--list")
    assert r.returncode == 2 and "6 runs, more than sweep.max_runs = 5" in r.stderr, r.stderr


def test_list_streams_the_runs_before_a_bad_one(airpilot, tmp_path):
    """The runs are printed as they are expanded: the good ones come out before the bad value
    stops the listing with exit 2, naming where it is written."""
    path = tmp_path / "stream.toml"
    path.write_text('[sweep.axes]\n"reward.variant" = ["paper", "dense",\n  "fancy"]\n')
    r = sweep(airpilot, str(path), "--list")
    assert r.returncode == 2
    assert f"{path}:3:3" in r.stderr, r.stderr
    assert r.stdout.splitlines()[0] == "sweep 'stream': 3 runs"
    assert len(r.stdout.splitlines()) == 3  # the header and the two good runs


def test_a_bad_max_runs_exits_2_naming_the_place(airpilot, tmp_path):
    for value, why in [("0", "value 0 is out of range [1, 2147483647]"),
                       ("-5", "value -5 is out of range [1, 2147483647]"),
                       ("2147483648", "value 2147483648 is out of range [1, 2147483647]"),
                       ('"many"', 'expected int (an integer), got string "many"'),
                       ("1.5", "expected int (an integer), got float 1.5")]:
        path = tmp_path / "bad.toml"
        path.write_text(f"[sweep]\nmax_runs = {value}\n")
        r = sweep(airpilot, str(path), "--list")
        assert r.returncode == 2, value
        assert f"{path}:2:12: sweep.max_runs: {why}" in r.stderr, r.stderr


def test_a_100000_value_axis_lists_every_run(airpilot, tmp_path):
    """Expansion is linear in an axis's length: an axis of 100,000 values (at max_runs) lists
    every run, in order, then the sweep id. Each run parsed the whole file before, every value of
    the axis in it: 12 runs/s, 2.3 h. No clock here: SweepTest.ExpansionIsLinearInAnAxissLength
    counts the allocations per run."""
    n = 100000
    path = tmp_path / "long.toml"
    values = ", ".join(repr(0.5 + i * 1e-6) for i in range(n))
    path.write_text(f'[sweep]\n[sweep.axes]\n"cascade.MPC_XY_P" = [{values}]\n')
    r = sweep(airpilot, str(path), "--list")
    assert r.returncode == 0, r.stderr[-2000:]
    lines = r.stdout.splitlines()
    assert len(lines) == n + 2
    assert lines[0] == f"sweep 'long': {n} runs"
    assert [int(line.split()[0]) for line in lines[1:-1]] == list(range(n))
    assert len({line.split()[1] for line in lines[1:-1]}) == n  # n distinct run ids
    assert lines[-1].startswith("sweep id ")
