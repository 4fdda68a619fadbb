"""scripts/mutants.sh without its long run: the list stays in step with the code, and bad
arguments or a stale mutant are refused by name with exit 2 before anything is copied or built.

The run itself (a build per mutant, about 20 minutes) is on demand: docs/reliability.md.
"""

import pathlib
import shutil
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "mutants.sh"


def run(*args, script=SCRIPT):
    return subprocess.run(["bash", str(script), *args], capture_output=True, text=True)


def test_every_original_text_is_still_found_once():
    # Fails when an edit of the code leaves a mutant pointing at text that is gone or repeated.
    r = run("--check")
    assert r.returncode == 0, r.stderr
    assert "original text of each of the" in r.stdout


def test_the_list_covers_every_area_with_at_least_twenty_mutants():
    r = run("--list")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert len(lines) >= 20
    files = {line.split()[1].rstrip(":") for line in lines}
    for needed in ("envs/gain_law.h", "envs/reward.cc", "envs/leg_metrics.cc",
                   "agents/ppo/ppo_loss.cc", "agents/ppo/rollout_buffer.cc",
                   "agents/ppo/ppo_trainer.cc", "agents/planning/planner_params.cc",
                   "experiments/results/statistics.cc"):
        assert needed in files, needed
    assert any(f.startswith("envs/control/") for f in files)
    ids = [line.split()[0] for line in lines]
    assert len(ids) == len(set(ids)), "mutant ids must be unique"


def test_bad_arguments_exit_2_naming_them():
    r = run("--frobnicate")
    assert r.returncode == 2
    assert "unknown argument '--frobnicate'" in r.stderr
    r = run("--only")
    assert r.returncode == 2
    assert "--only needs" in r.stderr
    r = run("--only", "tilt-limit-boundary,no-such-mutant", "--check")
    assert r.returncode == 2
    assert "no mutant 'no-such-mutant'" in r.stderr


def _tree_with(tmp_path, reward_text):
    """A stand-in repository: the script, and envs/reward.cc with the given text."""
    (tmp_path / "scripts").mkdir()
    shutil.copy(SCRIPT, tmp_path / "scripts" / "mutants.sh")
    (tmp_path / "envs").mkdir()
    (tmp_path / "envs" / "reward.cc").write_text(reward_text)
    return tmp_path / "scripts" / "mutants.sh"


def test_a_stale_mutant_is_refused_naming_its_file(tmp_path):
    original = "if (s.max_tilt_deg > params.tilt_limit)"
    script = _tree_with(tmp_path, "// the penalty moved elsewhere\n")
    r = run("--only", "tilt-limit-boundary", "--check", script=script)
    assert r.returncode == 2
    assert "tilt-limit-boundary" in r.stderr and "occurs 0 times in envs/reward.cc" in r.stderr
    (tmp_path / "envs" / "reward.cc").write_text(f"{original}\n{original}\n")
    r = run("--only", "tilt-limit-boundary", "--check", script=script)
    assert r.returncode == 2
    assert "occurs 2 times in envs/reward.cc" in r.stderr
    (tmp_path / "envs" / "reward.cc").write_text(f"{original}\n")
    assert run("--only", "tilt-limit-boundary", "--check", script=script).returncode == 0


def test_a_missing_file_is_refused_naming_it(tmp_path):
    script = _tree_with(tmp_path, "")
    r = run("--only", "eq8-distance", "--check", script=script)
    assert r.returncode == 2
    assert "envs/leg_metrics.cc" in r.stderr and "no such file" in r.stderr
