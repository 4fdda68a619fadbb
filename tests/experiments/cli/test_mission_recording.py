"""`airpilot mission --out`: the flight with its planned path in a results file that h5py reads
and `airpilot render` turns into a video; an existing output is refused before anything flies;
the stored config flies the mission again; output that cannot be written fails."""
import json
import os
import subprocess

import h5py
import numpy as np

# tests/experiments/cli/ -> the repository root
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def test_mission_is_recorded_and_renders(airpilot, tmp_path):
    out = tmp_path / "mission.h5"
    r = subprocess.run([airpilot, "mission", "--scene", "models/scenes/narrow_gap.xml", "--controller",
                        "fixed-pid", "--out", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        (run_id, g), = f["runs"].items()
        m = g["mission"].attrs
        assert m["reached_goal"] == 1 and m["collisions"] == 0
        t = g["trajectories/leg_0"]
        path = t["planned_path"][()]
        assert path.shape[0] >= 2 and path.shape[1] == 3
        assert np.allclose(path[0], [0.5, 0.5, 1.0], atol=0.05) and np.allclose(path[-1], [9.5, 9.5, 1.5], atol=0.05)
        p = t["position"][()]
        assert np.linalg.norm(p[-1] - [9.5, 9.5, 1.5]) < 0.15
        assert "[planner]" in g["config_toml"][()].decode()
        samples = t["time"].shape[0]
    video = tmp_path / "mission.mp4"
    r = subprocess.run([airpilot, "render", str(out), "--run", run_id, "--out", str(video), "--set",
                        "render.width=320", "--set", "render.height=240", "--json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert video.stat().st_size > 10000
    # Refused before flying: the existing file is left as it was.
    before = out.stat().st_mtime_ns
    r = subprocess.run([airpilot, "mission", "--scene", "models/scenes/narrow_gap.xml", "--controller",
                        "fixed-pid", "--out", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "exists" in r.stderr and "flew" not in r.stdout
    assert out.stat().st_mtime_ns == before


# tuned-pid with a tiny search: the flight's file says who flew it, how long it took, and its stored
# config flies the same mission again.
TUNED = ["--controller", "tuned-pid", "--set", "baselines.tune_budget=2", "--set",
         "baselines.tune_population=2", "--set", "baselines.tune_elites=1", "--set",
         "baselines.tune_targets=1"]


def test_the_stored_config_reruns_the_flight_it_describes(airpilot, tmp_path):
    out = tmp_path / "tuned.h5"
    scene = ["--scene", "models/scenes/empty_lab.xml"]
    r = subprocess.run([airpilot, "mission", *scene, *TUNED, "--start", "1,1,1", "--goal", "3,2,1.5",
                        "--seed", "3", "--out", str(out), "--json"], capture_output=True, text=True,
                       cwd=ROOT)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        (run_id, g), = f["runs"].items()
        assert g.attrs["controller"] == "tuned-pid" and g.attrs["seed"] == 3
        assert g.attrs["wall_s"] > 0
        assert g["trajectories/leg_0"].attrs["controller"] == "tuned-pid"  # render's label
        stored = g["config_toml"][()].decode()
    assert 'controller = "tuned-pid"' in stored
    assert "start = [1.0, 1.0, 1.0]" in stored and "goal = [3.0, 2.0, 1.5]" in stored
    config = tmp_path / "stored.toml"
    config.write_text(stored)
    again = subprocess.run([airpilot, "mission", *scene, "--controller", "tuned-pid", "--config",
                            str(config), "--json"], capture_output=True, text=True, cwd=ROOT)
    assert again.returncode == 0, again.stderr
    first, second = json.loads(r.stdout), json.loads(again.stdout)
    for key in ("start", "goal", "reached_goal", "time_s", "flown_m", "mean_path_error_m"):
        assert first[key] == second[key], key
    assert first["controller"] == "tuned-pid"


def test_a_full_stdout_is_a_failure_naming_stdout(airpilot, tmp_path):
    out = tmp_path / "mission.h5"
    r = subprocess.run([airpilot, "mission", "--scene", "models/scenes/empty_lab.xml", "--controller",
                        "px4-default", "--goal", "2,1,1", "--out", str(out)], capture_output=True,
                       text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    ok = subprocess.run([airpilot, "report", str(out)], capture_output=True, text=True)
    assert ok.returncode == 0 and "px4-default" in ok.stdout, ok.stderr
    for args in (["report", str(out)], ["report", str(out), "--json"],
                 ["eval", "--episodes", "1", "--set", "task.episode_steps=60", "--json"]):
        with open("/dev/full", "w") as full:
            r = subprocess.run([airpilot, *args], stdout=full, stderr=subprocess.PIPE, text=True)
        assert r.returncode == 1, (args, r.stderr)
        assert "cannot write to stdout: No space left on device" in r.stderr, (args, r.stderr)
