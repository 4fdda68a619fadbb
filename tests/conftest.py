"""Shared pytest fixtures: the built airpilot binary and a small real results file made by it."""
import os
import shutil
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope="session")
def airpilot():
    path = os.environ.get("AIRPILOT_BIN", os.path.join(ROOT, "build", "bin", "airpilot"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"no airpilot binary at {path}: build first (bash scripts/setup.sh)")
    return path


@pytest.fixture(scope="session")
def tiny_results(airpilot, tmp_path_factory):
    """tests/data/sweeps/tiny.toml run whole: 3 controllers x 2 seeds, with training."""
    out = tmp_path_factory.mktemp("tiny") / "tiny.h5"
    subprocess.run([airpilot, "sweep", os.path.join(ROOT, "tests/data/sweeps/tiny.toml"),
                    "--out", str(out), "--jobs", "2"], check=True, capture_output=True)
    return str(out)


@pytest.fixture(scope="session")
def tiny_shards(airpilot, tmp_path_factory):
    """tiny.toml's two shards (--shard 0/2, 1/2) and their merge."""
    folder = tmp_path_factory.mktemp("tiny_shards")
    config = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")
    paths = []
    for i in range(2):
        out = str(folder / f"shard{i}.h5")
        subprocess.run([airpilot, "sweep", config, "--shard", f"{i}/2", "--out", out, "--jobs", "2"],
                       check=True, capture_output=True)
        paths.append(out)
    merged = str(folder / "merged.h5")
    subprocess.run([airpilot, "merge", *paths, "--out", merged], check=True, capture_output=True)
    return paths, merged


@pytest.fixture
def small_stack_scene(tmp_path):
    """The Clover scene with the Clover too heavy to lift off (15 times its mass) and a MuJoCo
    stack that holds a flight but not a landing: its first contact with the floor overflows the
    stack inside mj_step, a MuJoCo error ("Stack overflow"). In tmp_path/model/."""
    folder = tmp_path / "model"
    folder.mkdir()
    models = os.path.join(ROOT, "models", "airframes", "clover4")
    with open(os.path.join(models, "scene.xml")) as f:
        scene = f.read()
    assert 'nstack="50000"' in scene
    (folder / "scene.xml").write_text(scene.replace('nstack="50000"', 'nstack="150"'))
    with open(os.path.join(models, "clover4.xml")) as f:
        drone = f.read()
    assert 'mass="1.5"' in drone
    (folder / "clover4.xml").write_text(drone.replace('mass="1.5"', 'mass="22.5"', 1))
    return str(folder / "scene.xml")


@pytest.fixture
def airframe_copy(tmp_path):
    """copy(name, toml={old: new}, mjcf={old: new}): models/airframes/clover4 copied to
    tmp_path/name with each `old` of its airframe.toml and its MJCF replaced once (each must be
    there); returns the folder, for model.airframe_dir."""
    def copy(name, toml=None, mjcf=None):
        folder = tmp_path / name
        shutil.copytree(os.path.join(ROOT, "models", "airframes", "clover4"), folder)
        for file, edits in (("airframe.toml", toml or {}), ("clover4.xml", mjcf or {})):
            text = (folder / file).read_text()
            for old, new in edits.items():
                assert old in text, (file, old)
                text = text.replace(old, new, 1)
            (folder / file).write_text(text)
        return folder
    return copy


@pytest.fixture(autouse=True)
def _remove_tmp_path(request):
    """Each test's tmp_path goes when the test ends: pytest itself keeps the last three runs'
    folders, and a test leaves nothing behind."""
    yield
    path = request.node.funcargs.get("tmp_path")
    if path is not None:
        shutil.rmtree(path, ignore_errors=True)


@pytest.fixture(scope="session", autouse=True)
def _remove_session_tmp(tmp_path_factory):
    """The session's folders (tiny_results' sweep, say) go when the session ends."""
    yield
    shutil.rmtree(tmp_path_factory.getbasetemp(), ignore_errors=True)
