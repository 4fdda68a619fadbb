"""A run's identity holds the model files it reads (experiments/sweep/run_inputs.cc): editing the
MJCF a sweep's config points to changes its run ids and training key, and a `--resume` of runs
flown with the old file is refused, naming it (docs/experiments.md, docs/hdf5.md)."""
import json
import os
import shutil
import subprocess

import h5py

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")


def model_copy(tmp_path):
    """models/airframes/clover4 copied: scene.xml includes clover4.xml, which holds the drone's mass."""
    folder = tmp_path / "clover4"
    shutil.copytree(os.path.join(ROOT, "models/airframes/clover4"), folder)
    return folder


def sweep(airpilot, scene, out, *extra):
    return subprocess.run([airpilot, "sweep", TINY, "--set", f"model.path={scene}", "--out", out,
                           "--jobs", "2", *extra], capture_output=True, text=True)


def ids(airpilot, scene):
    r = subprocess.run([airpilot, "sweep", TINY, "--set", f"model.path={scene}", "--list",
                        "--json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return [run["id"] for run in json.loads(r.stdout)["runs"]]


def test_an_edited_model_file_changes_the_ids_and_refuses_the_resume(airpilot, tmp_path):
    folder = model_copy(tmp_path)
    scene, drone = folder / "scene.xml", folder / "clover4.xml"
    out = str(tmp_path / "r.h5")
    r = sweep(airpilot, scene, out)
    assert r.returncode == 0, r.stderr
    before = ids(airpilot, scene)
    with h5py.File(out, "r") as f:
        run = next(g for g in f["runs"].values() if g.attrs["controller"] == "px4-default")
        lines = run["inputs"][()].decode().splitlines()
        run_id, config = run.attrs["id"], run["config_toml"][()].decode()
    # The hash of each file read, under its name: the scene, the drone it includes, the airframe.
    assert [line.split(" ", 1)[1] for line in lines] == [str(scene), str(drone),
                                                        "models/airframes/clover4/airframe.toml"]
    # Another sweep's run finished in its parts folder, not yet in its results file.
    other = str(tmp_path / "other.h5")
    os.makedirs(other + ".parts")
    (tmp_path / "run.toml").write_text(config)
    part = os.path.join(other + ".parts", run_id + ".h5")
    r = subprocess.run([airpilot, "run", str(tmp_path / "run.toml"), "--out", part],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr

    # The drone made heavier in the included file only: 1.5 kg -> 1.9 kg.
    text = drone.read_text()
    assert text.count('mass="1.5"') == 1
    drone.write_text(text.replace('mass="1.5"', 'mass="1.9"'))
    after = ids(airpilot, scene)
    assert set(before).isdisjoint(after)  # every run reads the drone

    r = sweep(airpilot, scene, out, "--resume")
    assert r.returncode == 2, r.stderr
    assert f"{drone} changed since run" in r.stderr
    assert out in r.stderr
    with h5py.File(out, "r") as f:  # untouched
        assert sorted(f["runs"]) == sorted(before)
    r = sweep(airpilot, scene, other, "--resume")
    assert r.returncode == 2, r.stderr
    assert f"{drone} changed since run {run_id} in {part}" in r.stderr

    # Put back as it was, the resume goes on (nothing left to do).
    drone.write_text(text)
    assert ids(airpilot, scene) == before
    r = sweep(airpilot, scene, out, "--resume")
    assert r.returncode == 0, r.stderr


def test_a_training_resumed_after_its_model_file_changed_is_refused(airpilot, tmp_path):
    folder = model_copy(tmp_path)
    scene, drone = folder / "scene.xml", folder / "clover4.xml"
    out = str(tmp_path / "train")
    base = [airpilot, "train", "--set", f"model.path={scene}", "--set", "ppo.n_steps=128",
            "--set", "ppo.batch_size=64", "--set", "ppo.n_epochs=1", "--set",
            "train.eval_interval=0", "--set", "train.checkpoint_interval=128", "--out", out]
    r = subprocess.run(base + ["--timesteps", "128"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = drone.read_text()
    drone.write_text(text.replace('mass="1.5"', 'mass="1.9"'))
    r = subprocess.run(base + ["--timesteps", "256", "--resume"], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert f"{drone} changed since {out}/checkpoint.ckpt was made with it" in r.stderr
    drone.write_text(text)
    r = subprocess.run(base + ["--timesteps", "256", "--resume"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
