"""`airpilot sweep`'s bad input: a --shard past 32 bits, an --emit-slurm script a path or a value
could inject shell code into, an --emit-slurm target that exists or cannot be created, a file with
no [sweep] table and a sweep name that cannot name a file. Each exits 2 naming the flag, file or
key, and writes nothing."""
import os
import shlex
import stat
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")


def sweep(airpilot, *args, **kwargs):
    return subprocess.run([airpilot, "sweep", *[str(a) for a in args]], capture_output=True,
                          text=True, **kwargs)


def test_a_shard_that_does_not_fit_is_refused_not_wrapped(airpilot, tmp_path):
    out = tmp_path / "r.h5"
    # sscanf's %d read 1/4294967298 as 1/2 and 0/99999999999 as one run.
    for shard in ["1/4294967298", "0/99999999999", "4294967296/4294967297", "0/2147483648",
                  "0/18446744073709551617", "1/-4294967295", "2/2", "-1/2", "0/0", "1/2x",
                  " 1/2", "1", ""]:
        r = sweep(airpilot, TINY, "--shard", shard, "--out", out)
        assert r.returncode == 2, (shard, r.stderr)
        assert f"--shard '{shard}'" in r.stderr and "2147483647" in r.stderr, r.stderr
        assert os.listdir(tmp_path) == [], shard  # no results, no log, no lock


def emit(airpilot, out, script, *args):
    return sweep(airpilot, TINY, "--emit-slurm", script, "--out", out, "--shards", "2", *args)


def test_emitted_script_runs_no_code_from_the_paths(airpilot, tmp_path):
    # A folder name with a command substitution, backquotes, a quote and a space: the task must get
    # it verbatim, and nothing in it may run.
    folder = tmp_path / "o$(touch PWNED) `touch PWNED2` it's"
    out = folder / "r.h5"
    script = tmp_path / "job.sbatch"
    r = emit(airpilot, out, script, "--set", "evaluation.episodes=2", "--set",
             "render.ffmpeg=/x/$(touch PWNED3) 'ff'")
    assert r.returncode == 0, r.stderr
    assert os.stat(script).st_mode & stat.S_IXUSR
    text = script.read_text()
    assert subprocess.run(["bash", "-n", str(script)], capture_output=True).returncode == 0
    assert f"#SBATCH --output={folder}/r.slurm-%A_%a.out\n" in text  # sbatch's, not the shell's
    merge = next(line for line in text.splitlines() if line.startswith("#   "))
    assert shlex.split(merge[1:])[1:] == ["merge", f"{folder}/r.shard*.h5", "--out", str(out)]
    # The task's command, with the airpilot binary replaced by one that records its arguments.
    binary = "'" + os.path.realpath(airpilot).replace("'", "'\\''") + "'"
    assert f"exec {binary} sweep " in text, text
    args_file = tmp_path / "args"
    fake = tmp_path / "fake.sh"
    fake.write_text(f"#!/bin/sh\nprintf '%s\\0' \"$@\" > '{args_file}'\n")
    fake.chmod(0o755)
    task = tmp_path / "task.sh"
    task.write_text(text.replace(f"exec {binary} ", f"exec '{fake}' "))
    env = dict(os.environ, SLURM_ARRAY_TASK_ID="1")
    done = subprocess.run(["bash", str(task)], cwd=tmp_path, env=env, capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    args = args_file.read_text().split("\0")[:-1]
    assert args == ["sweep", TINY, "--shard", "1/2", "--out", f"{folder}/r.shard1.h5", "--jobs",
                    "1", "--resume", "--log-level", "info", "--set", "evaluation.episodes=2",
                    "--set", "render.ffmpeg=/x/$(touch PWNED3) 'ff'"]
    assert not [p for p in os.listdir(tmp_path) if p.startswith("PWNED")]
    assert not folder.exists()  # emitting runs nothing and makes no folder


def test_a_control_character_in_an_sbatch_value_is_refused(airpilot, tmp_path):
    script = tmp_path / "job.sbatch"
    out = tmp_path / "r.h5"
    for flag in ["--time", "--partition", "--mem", "--account"]:
        for value in ["01:00:00\ntouch PWNED", "a\rb", "a\tb", "a\x1bb"]:
            r = emit(airpilot, out, script, flag, value)
            assert r.returncode == 2, (flag, value, r.stderr)
            assert f"{flag} " in r.stderr and "control character" in r.stderr, r.stderr
    r = emit(airpilot, tmp_path / "a\nb" / "r.h5", script)
    assert r.returncode == 2 and "--out " in r.stderr and "control character" in r.stderr, r.stderr
    # The same in the sweep file: [sweep.slurm] and the name, at their line.
    config = tmp_path / "s.toml"
    for table, line in [('[sweep.slurm]\ntime = "01:00:00\\ntouch PWNED"\n', "sweep.slurm.time"),
                        ('[sweep]\nname = "x\\ntouch PWNED"\n', "sweep.name")]:
        config.write_text(f'base = "{TINY}"\n' + table)
        r = sweep(airpilot, config, "--emit-slurm", script, "--out", out)
        assert r.returncode == 2, r.stderr
        assert f"{config}:3:" in r.stderr and line in r.stderr, r.stderr
    assert sorted(os.listdir(tmp_path)) == ["s.toml"]  # no script, no temporary file


def test_emit_slurm_writes_only_a_new_file_in_a_folder_that_exists(airpilot, tmp_path):
    out = tmp_path / "r.h5"
    script = tmp_path / "notes.txt"
    script.write_text("someone's notes\n")
    r = emit(airpilot, out, script)
    assert r.returncode == 2, r.stderr
    assert f"--emit-slurm {script}: exists (nothing was overwritten)" in r.stderr, r.stderr
    assert script.read_text() == "someone's notes\n"
    missing = tmp_path / "nowhere" / "job.sbatch"
    r = emit(airpilot, out, missing)
    assert r.returncode == 2, r.stderr
    assert f"--emit-slurm {missing}: no such folder {tmp_path / 'nowhere'}" in r.stderr, r.stderr
    assert ".tmp" not in r.stderr
    # Empty: it ran the whole sweep locally.
    r = emit(airpilot, out, "")
    assert r.returncode == 2 and "--emit-slurm: an empty path" in r.stderr, r.stderr
    assert sorted(os.listdir(tmp_path)) == ["notes.txt"]  # no results, no log, no script
    r = emit(airpilot, out, tmp_path / "job.sbatch")
    assert r.returncode == 0, r.stderr
    assert sorted(os.listdir(tmp_path)) == ["job.sbatch", "notes.txt"]  # no temporary file left


def test_a_file_without_a_sweep_table_is_refused(airpilot, tmp_path):
    out = tmp_path / "r.h5"
    for name, text in [("empty.toml", ""), ("run.toml", '[run]\ncontroller = "px4-default"\n')]:
        config = tmp_path / name
        config.write_text(text)
        for args in (["--out", out], ["--list"], ["--emit-slurm", tmp_path / "job.sbatch", "--out", out]):
            r = sweep(airpilot, config, *args)
            assert r.returncode == 2, (name, args, r.stderr)
            assert f"{config}: no [sweep] table" in r.stderr and "airpilot run FILE" in r.stderr
            assert r.stdout == ""
    assert sorted(os.listdir(tmp_path)) == ["empty.toml", "run.toml"]
    # A base's [sweep] table is the file's.
    on_base = tmp_path / "on_base.toml"
    on_base.write_text(f'base = "{TINY}"\n[evaluation]\nepisodes = 1\n')
    r = sweep(airpilot, on_base, "--list")
    assert r.returncode == 0 and r.stdout.startswith("sweep 'tiny': 6 runs"), r.stderr


def test_a_sweep_name_that_cannot_name_a_file_is_refused(airpilot, tmp_path):
    config = tmp_path / "s.toml"
    for name in ['""', '"a/b"', '"a\\tb"', '"a\\u001bb"']:
        config.write_text(f'base = "{TINY}"\n\n[sweep]\nname = {name}\n')
        r = sweep(airpilot, config, "--out", tmp_path / "r.h5")
        assert r.returncode == 2, (name, r.stderr)
        assert f"{config}:4:8: sweep.name: must be a non-empty name" in r.stderr, r.stderr
    assert os.listdir(tmp_path) == ["s.toml"]
