"""`airpilot mission --out`: the flight with its planned path in a results file that h5py reads
and `airpilot render` turns into a video; an existing output is refused before anything flies."""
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
