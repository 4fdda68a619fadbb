"""The Slurm job array end to end against a real one-node Slurm (scripts/slurm_local.sh):
--emit-slurm, sbatch, wait, merge, and the merged file equals the whole sweep."""
import os
import subprocess
import sys
import time

import pytest

# tests/experiments/cli/ -> the repository root
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")
SLURM = os.path.join(ROOT, "scripts/slurm_local.sh")


@pytest.fixture
def slurm(tmp_path):
    if os.geteuid() != 0:
        pytest.skip("starting munge and the Slurm daemons needs root (the CI runs as root)")
    state = str(tmp_path / "slurm")
    subprocess.run(["bash", SLURM, "start", state], check=True, capture_output=True, timeout=120)
    env = dict(os.environ, SLURM_CONF=os.path.join(state, "slurm.conf"))
    try:
        yield env
    finally:
        subprocess.run(["bash", SLURM, "stop", state], capture_output=True, timeout=120)


def test_job_array_merges_to_the_whole_sweep(airpilot, tiny_results, slurm, tmp_path):
    out = str(tmp_path / "results.h5")
    script = str(tmp_path / "tiny.sbatch")
    subprocess.run([airpilot, "sweep", TINY, "--emit-slurm", script, "--out", out, "--shards", "3",
                    "--cpus-per-task", "1", "--mem", "500M", "--time", "00:10:00"],
                   check=True, capture_output=True)
    text = open(script).read()
    assert "#SBATCH --array=0-2" in text and "#SBATCH --cpus-per-task=1" in text
    submitted = subprocess.run(["sbatch", "--parsable", script], env=slurm, check=True,
                               capture_output=True, text=True)
    job = submitted.stdout.strip().split(";")[0]
    end = time.time() + 300
    while subprocess.run(["squeue", "-h", "-j", job], env=slurm, capture_output=True, text=True).stdout.strip():
        assert time.time() < end, "the array did not finish in 5 minutes"
        time.sleep(0.5)
    info = subprocess.run(["scontrol", "show", "job", job, "-o"], env=slurm, capture_output=True,
                          text=True).stdout
    assert info.count("JobState=COMPLETED") == 3, info
    shards = [str(tmp_path / f"results.shard{i}.h5") for i in range(3)]
    for s in shards:
        assert os.path.exists(s), f"{s} missing; task logs: {os.listdir(tmp_path)}"
    subprocess.run([airpilot, "merge", *shards, "--out", out], check=True, capture_output=True)
    compare = subprocess.run([sys.executable, os.path.join(ROOT, "analysis/compare.py"), out, tiny_results],
                             capture_output=True, text=True)
    assert compare.returncode == 0, compare.stdout
