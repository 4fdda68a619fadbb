"""Where a sweep's runs find their model: from the folder of the file that set model.path (the
sweep file, or a base in another folder), as the plan does, though each run reads its config back
from the parts folder (issue 24 §4)."""
import os
import shutil
import subprocess

from conftest import ROOT

SWEEP = """base = "../shared/base.toml"

[evaluation]
episodes = 1
trajectories = 0

[sweep]
name = "model_folders"
seeds = 2

[sweep.axes]
"run.controller" = ["px4-default"]
"""


def test_a_model_named_by_a_base_in_another_folder_is_found_by_every_run(airpilot, tmp_path):
    shared, sweeps, elsewhere = tmp_path / "shared", tmp_path / "sweeps", tmp_path / "elsewhere"
    for folder in (shared, sweeps, elsewhere):
        folder.mkdir()
    # The model beside the base (a copy with its meshes), named relative to the base.
    shutil.copytree(os.path.join(ROOT, "models", "airframes", "clover4"), shared / "my_drone")
    (shared / "base.toml").write_text('[model]\npath = "my_drone/scene.xml"\n')
    (sweeps / "sweep.toml").write_text(SWEEP)
    # Run from a third folder, so that neither the working folder nor the sweep file's folder
    # holds my_drone/: only the base's folder does.
    r = subprocess.run([airpilot, "sweep", str(sweeps / "sweep.toml"), "--out", "r.h5",
                        "--jobs", "2"], cwd=elsewhere, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    report = subprocess.run([airpilot, "report", "r.h5"], cwd=elsewhere, capture_output=True,
                            text=True, timeout=60)
    assert report.returncode == 0, report.stderr
    assert "2 runs complete, 0 failed" in report.stdout, report.stdout
