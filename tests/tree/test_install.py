"""`cmake --install build --prefix P` gives a command and a Python package that work from any
folder: installed into a temporary prefix, run from another temporary folder with no checkout in
sight (no AIRPILOT_* variable, nothing of the build tree on any path), `eval`, a small sweep whose
config names a model beside it, `report` on that sweep and `import airpilot` all work; the
models come from P/share/airpilot. A config naming a model that is nowhere is refused (exit 2)
naming the key, the file and every place tried."""
import os
import shutil
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

SWEEP = """# A sweep whose model is a file beside it, named relative to it.
[model]
path = "my_drone/scene.xml"

[evaluation]
episodes = 1
trajectories = 0

[sweep]
name = "installed"
seeds = 2

[sweep.axes]
"run.controller" = ["px4-default"]
"""


def build_of(airpilot):
    return os.path.dirname(os.path.dirname(airpilot))


def python_built(airpilot):
    """The Python module is part of the build (and so of the install) unless
    -DAIRPILOT_BUILD_PYTHON=OFF."""
    return os.path.isdir(os.path.join(build_of(airpilot), "python", "airpilot"))


@pytest.fixture(scope="module")
def prefix(airpilot, tmp_path_factory):
    build = build_of(airpilot)
    p = tmp_path_factory.mktemp("prefix")
    subprocess.run(["cmake", "--install", build, "--prefix", str(p)], check=True,
                   capture_output=True)
    return p


def clean_env(**extra):
    """The environment without anything that points into the checkout."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("AIRPILOT") and k not in ("PYTHONPATH", "OLDPWD")}
    env["PWD"] = "/"
    env.update(extra)
    return env


def run(args, cwd, **extra):
    return subprocess.run(args, cwd=cwd, env=clean_env(**extra), capture_output=True, text=True,
                          timeout=300)


def test_the_install_holds_the_command_the_data_and_the_package(airpilot, prefix):
    for path in ("bin/airpilot", "share/airpilot/models/airframes/clover4/scene.xml",
                 "share/airpilot/experiments/configs/paper.toml", "share/airpilot/analysis/compare.py"):
        assert (prefix / path).exists(), path
    if python_built(airpilot):
        assert (prefix / "lib/python3/dist-packages/airpilot/__init__.py").exists()
        assert list((prefix / "lib/python3/dist-packages/airpilot").glob("_core*.so"))
    # A copy, not links back into the checkout.
    assert not (prefix / "share/airpilot/models").is_symlink()


def test_eval_sweep_report_and_import_work_outside_the_checkout(airpilot, prefix, tmp_path):
    work = tmp_path / "elsewhere"
    (work / "cfg").mkdir(parents=True)
    built_python = python_built(airpilot)
    airpilot = str(prefix / "bin" / "airpilot")
    # eval: the default model, models/airframes/clover4/scene.xml, from P/share/airpilot.
    r = run([airpilot, "eval", "--controller", "px4-default", "--episodes", "1", "--json"], work)
    assert r.returncode == 0, r.stderr
    assert '"episodes"' in r.stdout or '"success_rate"' in r.stdout, r.stdout
    # A sweep whose model is beside its config (a copy of the installed one, with its meshes),
    # run from another folder: the sweep and its worker children resolve it from the config's
    # folder.
    shutil.copytree(prefix / "share/airpilot/models/airframes/clover4", work / "cfg" / "my_drone")
    (work / "cfg" / "tiny.toml").write_text(SWEEP)
    r = run([airpilot, "sweep", str(work / "cfg" / "tiny.toml"), "--out", "r.h5"], work)
    assert r.returncode == 0, r.stderr
    r = run([airpilot, "report", "r.h5"], work)
    assert r.returncode == 0, r.stderr
    assert "px4-default" in r.stdout
    # The Python package: found through PYTHONPATH alone, its model from P/share/airpilot.
    if not built_python:
        return
    code = ("import numpy as np\nimport airpilot\n"
            "env = airpilot.make_env()\n"
            "obs, info = env.reset(seed=0)\n"
            "obs, reward, terminated, truncated, info = env.step(np.zeros(3, np.float32))\n"
            "print('stepped', obs.shape)\n")
    r = run(["/usr/bin/python3", "-c", code], work,
            PYTHONPATH=str(prefix / "lib/python3/dist-packages"))
    assert r.returncode == 0, r.stderr
    assert "stepped" in r.stdout


def test_a_model_that_is_nowhere_names_the_key_the_file_and_the_places_tried(prefix, tmp_path):
    config = tmp_path / "c.toml"
    config.write_text('[model]\npath = "no_such/scene.xml"\n')
    r = run([str(prefix / "bin" / "airpilot"), "eval", "--config", str(config), "--episodes", "1"],
            tmp_path)
    assert r.returncode == 2, r.stderr
    assert f"{config}:2:1" in r.stderr and "model.path" in r.stderr, r.stderr
    for place in (tmp_path, prefix / "share" / "airpilot"):
        assert os.path.join(str(place), "no_such/scene.xml") in r.stderr, r.stderr


def test_a_moved_install_finds_its_data_where_it_now_is(prefix, tmp_path):
    moved = tmp_path / "moved"
    shutil.copytree(prefix, moved, symlinks=True)
    r = run([str(moved / "bin" / "airpilot"), "eval", "--controller", "px4-default", "--episodes",
             "1"], tmp_path)
    assert r.returncode == 0, r.stderr
    config = tmp_path / "c.toml"
    config.write_text('[model]\npath = "no_such/scene.xml"\n')
    r = run([str(moved / "bin" / "airpilot"), "eval", "--config", str(config)], tmp_path)
    assert r.returncode == 2 and str(moved / "share" / "airpilot") in r.stderr, r.stderr
