"""`airpilot render` on a real results file: the video is checked with ffprobe, the [render]
table renders a run's flights at its end, and every bad input gets exit code 2 and leaves no
partial MP4."""
import json
import os
import shutil
import subprocess

import h5py
import pytest

# tests/experiments/cli/ -> the repository root
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")
SMALL = ["--set", "render.width=320", "--set", "render.height=240"]


def probe(path):
    r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                        "stream=codec_name,pix_fmt,width,height,nb_read_frames:format=duration",
                        "-of", "json", path], capture_output=True, text=True, check=True)
    info = json.loads(r.stdout)
    return info["streams"][0], float(info["format"]["duration"])


def samples(path, run_selector_controller, seed=0):
    with h5py.File(path, "r") as f:
        for g in f["runs"].values():
            if g.attrs["controller"] == run_selector_controller and g.attrs["seed"] == seed:
                return g["trajectories/leg_0/time"].shape[0], g.attrs["id"]
    raise KeyError(run_selector_controller)


def test_renders_a_stored_flight_to_mp4(airpilot, tiny_results, tmp_path):
    out = tmp_path / "flight.mp4"
    r = subprocess.run([airpilot, "render", tiny_results, "--run", "controller=airpilot,seed=0",
                        "--out", str(out), "--frames", str(tmp_path / "frames"), "--json", *SMALL],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    n, run_id = samples(tiny_results, "airpilot")
    # One frame per stored sample at 25 frames/s: the agent rate, so every state is shown once.
    assert report["frames"] == n and report["run"] == run_id
    stream, duration = probe(str(out))
    assert stream["codec_name"] == "h264" and stream["pix_fmt"] == "yuv420p"
    assert (stream["width"], stream["height"]) == (320, 240)
    assert int(stream["nb_read_frames"]) == n
    assert duration == pytest.approx(n / 25.0, abs=0.05)
    assert len(os.listdir(tmp_path / "frames")) == n
    assert not [p for p in os.listdir(tmp_path) if ".tmp" in p]


def test_side_by_side(airpilot, tiny_results, tmp_path):
    out = tmp_path / "sbs.mp4"
    r = subprocess.run([airpilot, "render", tiny_results, "--run", "controller=px4-default,seed=0",
                        "--versus", "controller=airpilot,seed=0", "--out", str(out), *SMALL],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    stream, _ = probe(str(out))
    n = max(samples(tiny_results, "px4-default")[0], samples(tiny_results, "airpilot")[0])
    assert int(stream["nb_read_frames"]) == n  # the longer flight sets the length


def test_render_table_renders_at_the_end_of_each_run(airpilot, tmp_path):
    out = tmp_path / "r.h5"
    sweep = tmp_path / "videos.toml"
    sweep.write_text(f'base = "{TINY}"\n[render]\nvideos = 1\nwidth = 320\nheight = 240\n'
                     '[sweep]\nseeds = [0]\n[sweep.axes]\n"run.controller" = ["fixed-pid", "px4-default"]\n')
    r = subprocess.run([airpilot, "sweep", str(sweep), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    videos = sorted(os.listdir(str(out) + ".videos"))
    with h5py.File(out, "r") as f:
        ids = sorted(f["runs"])
    assert videos == sorted(f"{i}_leg0.mp4" for i in ids)
    stream, _ = probe(os.path.join(str(out) + ".videos", videos[0]))
    assert stream["codec_name"] == "h264"


def bad(airpilot, tmp_path, *args):
    out = tmp_path / "bad.mp4"
    # The file first: --set takes every value up to the next option.
    r = subprocess.run([airpilot, "render", args[0], *SMALL, *args[1:], "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert not out.exists()
    assert not [p for p in os.listdir(tmp_path) if p.startswith("bad.mp4")]
    return r.stderr


def test_bad_input(airpilot, tiny_results, tmp_path):
    assert "no such file" in bad(airpilot, tmp_path, str(tmp_path / "none.h5"), "--run", "x")
    assert "matches 0 runs" in bad(airpilot, tmp_path, tiny_results, "--run", "0000000000000000")
    assert "matches 2 runs" in bad(airpilot, tmp_path, tiny_results, "--run", "controller=airpilot")
    assert "no stored flight of leg 5" in bad(airpilot, tmp_path, tiny_results, "--run",
                                              "controller=airpilot,seed=0", "--leg", "5")
    assert "camera" in bad(airpilot, tmp_path, tiny_results, "--run", "controller=airpilot,seed=0",
                           "--set", "render.camera=nowhere")
    assert "GL" in bad(airpilot, tmp_path, tiny_results, "--run", "controller=airpilot,seed=0",
                       "--set", "render.width=32000", "--set", "render.height=32000")
    assert "ffmpeg" in bad(airpilot, tmp_path, tiny_results, "--run", "controller=airpilot,seed=0",
                           "--set", "render.ffmpeg=/nonexistent/ffmpeg")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    r = subprocess.run([airpilot, "render", tiny_results, "--run", "controller=airpilot,seed=0", "--out",
                        str(locked / "x.mp4"), *SMALL], capture_output=True, text=True)
    if os.geteuid() != 0:  # root writes anywhere
        assert r.returncode == 2 and "writ" in r.stderr
    # A folder that cannot exist (under a plain file): refused even for root, nothing written.
    (tmp_path / "plain").write_text("x")
    r = subprocess.run([airpilot, "render", tiny_results, *SMALL, "--run", "controller=airpilot,seed=0",
                        "--out", str(tmp_path / "plain" / "x.mp4")], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    # A trajectory without the datasets needed.
    broken = tmp_path / "broken.h5"
    shutil.copy(tiny_results, broken)
    with h5py.File(broken, "r+") as f:
        g = next(g for g in f["runs"].values() if g.attrs["controller"] == "airpilot" and g.attrs["seed"] == 0)
        del g["trajectories/leg_0/attitude"]
    assert "no 'attitude' dataset" in bad(airpilot, tmp_path, str(broken), "--run", "controller=airpilot,seed=0")


def test_any_prefix_that_fits_one_run_selects_it(airpilot, tiny_results, tmp_path):
    with h5py.File(tiny_results, "r") as f:
        ids = sorted(f["runs"].keys())

    def shortest_unique_prefix(run_id):
        return next(run_id[:n] for n in range(1, len(run_id) + 1)
                    if sum(i.startswith(run_id[:n]) for i in ids) == 1)

    # The leg check comes after the selection: its message names the run the prefix chose.
    for run_id in ids:
        prefix = shortest_unique_prefix(run_id)
        assert f"run {run_id} has no stored flight of leg 99" in bad(
            airpilot, tmp_path, tiny_results, "--run", prefix, "--leg", "99")
    # A prefix that fits several runs is refused, naming each of them.
    shared = max((a[:n] for a in ids for b in ids if a != b
                  for n in range(len(a)) if b.startswith(a[:n])), key=len)
    fits = [i for i in ids if i.startswith(shared)]
    message = bad(airpilot, tmp_path, tiny_results, "--run", shared)
    assert f"matches {len(fits)} runs" in message and all(i in message for i in fits)


def test_an_existing_video_is_rendered_again_but_no_other_file_is_written_over(airpilot,
                                                                              tiny_results,
                                                                              tmp_path):
    args = [airpilot, "render", tiny_results, "--run", "controller=px4-default,seed=0", *SMALL,
            "--set", "render.end_time=1"]
    video = tmp_path / "v.mp4"
    for _ in range(2):  # the second replaces the first (scripts/main.sh renders again on a rerun)
        r = subprocess.run([*args, "--out", str(video)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert probe(str(video))[0]["codec_name"] == "h264"
    for name, content in (("results.h5", open(tiny_results, "rb").read()), ("notes.txt", b"x\n")):
        other = tmp_path / name
        other.write_bytes(content)
        r = subprocess.run([*args, "--out", str(other)], capture_output=True, text=True)
        assert r.returncode == 2 and "is not an MP4 video (nothing was overwritten)" in r.stderr
        assert other.read_bytes() == content
