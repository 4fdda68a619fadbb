"""Hostile input the commands must refuse or report, losing nothing (docs/reliability.md):
a diverging training, a NaN checkpoint, two writers on one output, a results path that is no
HDF5 file."""
import fcntl
import os
import re
import socket
import struct
import subprocess
import time
import zlib

import h5py
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
TINY = os.path.join(ROOT, "tests/data/sweeps/tiny.toml")

# A legitimate but unstable PPO set-up: a huge entropy bonus at a learning rate of 1 drives the
# log-std up until the Gaussian's density overflows, within the second update.
DIVERGING = ["--set", "ppo.learning_rate=1", "--set", "ppo.ent_coef=10", "--set",
             "ppo.log_std_init=5", "--set", "ppo.max_grad_norm=1000000"]
SMALL = ["--set", "ppo.n_steps=1024", "--set", "train.eval_episodes=1"]


def run(*args, **kwargs):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)


def test_a_diverging_training_stops_and_keeps_its_last_good_checkpoint(airpilot, tmp_path):
    out = tmp_path / "train"
    r = run(airpilot, "train", "--timesteps", "8192", *SMALL, *DIVERGING,
            "--set", "train.checkpoint_interval=1024", "--out", out)
    assert r.returncode == 1, r.stderr
    assert "training diverged at 2048 timesteps" in r.stderr, r.stderr
    assert "no longer finite" in r.stderr and "checkpoint.ckpt at 1024 timesteps" in r.stderr
    # No final.ckpt, no temporary file (inputs.txt: the model files the training read).
    assert sorted(os.listdir(out)) == ["checkpoint.ckpt", "inputs.txt"]
    e = run(airpilot, "eval", "--controller", "airpilot", "--episodes", "1", "--checkpoint",
            out / "checkpoint.ckpt")
    assert e.returncode == 0, e.stderr  # the last good one: finite and loadable


def nan_checkpoint(source, target):
    """`source` with one network weight set to NaN and its CRC-32 made to match again."""
    data = bytearray(open(source, "rb").read())
    weights = data.index(b"NETW") + 4 + 8
    data[weights:weights + 4] = struct.pack("<f", float("nan"))
    data[-4:] = struct.pack("<I", zlib.crc32(bytes(data[:-4])))
    open(target, "wb").write(bytes(data))


def test_a_nan_checkpoint_is_refused_by_eval_and_resume(airpilot, tmp_path):
    out = tmp_path / "train"
    r = run(airpilot, "train", "--timesteps", "1024", *SMALL, "--out", out)
    assert r.returncode == 0, r.stderr
    bad = tmp_path / "nan.ckpt"
    nan_checkpoint(out / "final.ckpt", bad)
    e = run(airpilot, "eval", "--controller", "airpilot", "--checkpoint", bad)
    assert e.returncode == 2, e.stderr
    assert "nan.ckpt" in e.stderr and "non-finite network parameters" in e.stderr, e.stderr
    nan_checkpoint(out / "checkpoint.ckpt", out / "checkpoint.ckpt")
    before = open(out / "checkpoint.ckpt", "rb").read()
    r = run(airpilot, "train", "--resume", "--out", out)
    assert r.returncode == 2, r.stderr
    assert "non-finite" in r.stderr
    assert open(out / "checkpoint.ckpt", "rb").read() == before  # nothing written over it


def wait_for(path, proc, seconds=120):
    deadline = time.monotonic() + seconds
    while not os.path.exists(path):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.02)


def test_two_resumes_of_one_sweep_do_not_run_at_once(airpilot, tmp_path):
    out = tmp_path / "s.h5"
    first = subprocess.Popen([airpilot, "sweep", TINY, "--out", str(out), "--jobs", "1",
                              "--resume", "--set", "train.timesteps=8192"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(str(out) + ".parts", first)  # the first holds the lock by now
        second = run(airpilot, "sweep", TINY, "--out", out, "--jobs", "1", "--resume",
                     "--set", "train.timesteps=8192")
        assert second.returncode == 2, second.stderr
        assert f"airpilot sweep (PID {first.pid})" in second.stderr, second.stderr
        # The lock is the file's: a resume through a symlink to the output is refused alike
        # (it ran alongside, every run done twice, and replaced the link by a file).
        link = tmp_path / "link.h5"
        os.symlink(out, link)
        via_link = run(airpilot, "sweep", TINY, "--out", link, "--jobs", "1", "--resume",
                       "--set", "train.timesteps=8192")
        assert via_link.returncode == 2, via_link.stderr
        assert f"airpilot sweep (PID {first.pid})" in via_link.stderr, via_link.stderr
        for command in (["merge", out, "--out", out],
                        ["run", "--set", "run.controller=px4-default", "--out", out]):
            r = run(airpilot, *command)
            assert r.returncode == 2 and f"PID {first.pid}" in r.stderr, r.stderr
    finally:
        _, err = first.communicate(timeout=600)
    assert first.returncode == 0, err  # the first sweep was not disturbed: every run complete
    assert "6 of 6 runs complete, 0 failed" in err
    assert not os.path.exists(str(out) + ".lock")
    assert os.path.islink(link)


def test_a_path_that_is_no_hdf5_file_is_refused_naming_what_it_is(airpilot, tmp_path, tiny_shards):
    (tmp_path / "empty.h5").write_bytes(b"")
    (tmp_path / "text.h5").write_text("not hdf5\n")
    cases = {str(tmp_path / "none.h5"): "no such file", str(tmp_path): "is not a regular file",
             "/dev/null": "is not a regular file", str(tmp_path / "empty.h5"): "is empty (0 bytes)",
             str(tmp_path / "text.h5"): "is not an HDF5 file"}
    shard = tiny_shards[0][0]  # a good shard beside the bad one
    for path, what in cases.items():
        for args in (["report", path], ["merge", path, shard, "--out", tmp_path / "m.h5"],
                     ["render", path, "--run", "0", "--out", tmp_path / "v.mp4"]):
            r = run(airpilot, *args)
            assert r.returncode == 2, (args, r.stderr)
            assert path in r.stderr and what in r.stderr, (args, r.stderr)
            assert "Traceback" not in r.stderr and "HDF5-DIAG" not in r.stderr, r.stderr
        assert not (tmp_path / "m.h5").exists() and not (tmp_path / "v.mp4").exists()


def test_run_takes_its_config_from_file_or_config_once(airpilot, tmp_path):
    config = tmp_path / "fixed.toml"
    config.write_text('[run]\ncontroller = "fixed-pid"\n[evaluation]\nepisodes = 1\n'
                      '[task]\nepisode_steps = 60\n')
    out = tmp_path / "r.h5"
    r = run(airpilot, "run", "--config", config, "--out", out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        (g,) = f["runs"].values()
        assert g.attrs["controller"] == "fixed-pid"  # the file's, not the default airpilot
    missing = run(airpilot, "run", "--config", tmp_path / "none.toml", "--out", tmp_path / "m.h5")
    assert missing.returncode == 2 and "none.toml" in missing.stderr, missing.stderr
    twice = run(airpilot, "run", config, "--config", config, "--out", tmp_path / "t.h5")
    assert twice.returncode == 2 and "given twice" in twice.stderr, twice.stderr
    assert not (tmp_path / "m.h5").exists() and not (tmp_path / "t.h5").exists()


def test_two_trainings_into_one_folder_do_not_run_at_once_and_a_finished_one_stays(airpilot,
                                                                                   tmp_path):
    out = tmp_path / "t"
    first = subprocess.Popen([airpilot, "train", "--timesteps", "8192", "--out", str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(str(out) + ".lock", first)
        second = run(airpilot, "train", "--timesteps", "2048", "--seed", "5", "--out", out)
        assert second.returncode == 2, second.stderr
        assert f"airpilot train (PID {first.pid})" in second.stderr, second.stderr
    finally:
        _, err = first.communicate(timeout=600)
    assert first.returncode == 0, err
    # Only final.ckpt left (no checkpoint to resume): a new training there is refused.
    os.remove(out / "checkpoint.ckpt")
    before = (out / "final.ckpt").read_bytes()
    again = run(airpilot, "train", "--timesteps", "2048", "--out", out)
    assert again.returncode == 2 and "final.ckpt exists" in again.stderr, again.stderr
    assert (out / "final.ckpt").read_bytes() == before
    assert not os.path.exists(str(out) + ".lock")


def test_an_output_that_names_no_file_or_no_folder_is_refused(airpilot, tmp_path, tiny_shards):
    shards = tiny_shards[0]
    scene = os.path.join(ROOT, "models/scenes/empty_lab.xml")
    mission = ["mission", "--scene", scene, "--controller", "px4-default", "--goal", "2,1,1"]
    render = ["render", shards[0], "--run", "0"]
    commands = {"run": ["run", "--set", "run.controller=px4-default"],
                "merge": ["merge", *shards], "mission": mission, "train": ["train"]}
    for name, args in commands.items():
        r = run(airpilot, *args, "--out", "")
        assert r.returncode == 2 and "--out: an empty path" in r.stderr, (name, r.stderr)
    for flag in ("--out", "--frames"):
        r = run(airpilot, *render, flag, "")
        assert r.returncode == 2 and f"{flag}: an empty path" in r.stderr, (flag, r.stderr)
    for name in ("run", "merge", "mission"):
        target = tmp_path / "nofolder" / "x.h5"
        r = run(airpilot, *commands[name], "--out", target)
        assert r.returncode == 2, (name, r.stderr)
        assert f"no such folder {tmp_path / 'nofolder'}" in r.stderr, (name, r.stderr)
    assert os.listdir(tmp_path) == []


def test_a_device_or_a_huge_file_is_refused_without_reading_it(airpilot, tmp_path):
    # /dev/zero never ends: a reader that took it whole would grow until killed (the timeout
    # only keeps a regression from hanging the suite).
    for args in (["eval", "--controller", "airpilot", "--checkpoint", "/dev/zero"],
                 ["eval", "--controller", "airpilot", "--checkpoint", tmp_path],
                 ["train", "--resume", "--out", tmp_path / "t"], ["config", "--config", "/dev/zero"]):
        if args[0] == "train":
            (tmp_path / "t").mkdir()
            os.mkfifo(tmp_path / "t" / "checkpoint.ckpt")
        r = run(airpilot, *args, timeout=120)
        assert r.returncode == 2, (args, r.stderr)
        assert "not a regular file" in r.stderr, (args, r.stderr)
    huge = tmp_path / "huge.toml"
    with open(huge, "wb") as f:
        f.truncate(1 << 30)  # sparse: no disk used
    r = run(airpilot, "config", "--config", huge, timeout=120)
    assert r.returncode == 2 and "larger than 16 MB" in r.stderr, r.stderr


def test_mujoco_warnings_go_to_stderr_and_leave_no_log_file(airpilot, tmp_path):
    scene = tmp_path / "nan.xml"
    scene.write_text('<mujoco><custom><numeric name="room_min" data="0 0 0"/>'
                     '<numeric name="room_max" data="nan 10 3"/></custom><worldbody/></mujoco>')
    r = run(os.path.abspath(airpilot), "plan", "--scene", scene, "--json", cwd=tmp_path)
    assert r.returncode == 2 and "room_max" in r.stderr, r.stderr
    assert "MuJoCo warning: XML contains a 'NaN'" in r.stderr and r.stdout == ""
    assert sorted(os.listdir(tmp_path)) == ["nan.xml"]  # no MUJOCO_LOG.TXT


def test_a_sweep_refuses_a_config_beside_its_file(airpilot, tmp_path):
    config = tmp_path / "c.toml"
    config.write_text('[evaluation]\nepisodes = 1\n')
    for extra in (["--out", tmp_path / "s.h5"], ["--list"]):
        r = run(airpilot, "sweep", TINY, "--config", config, *extra)
        assert r.returncode == 2, r.stderr
        assert f"--config {config}: a sweep takes its config from FILE" in r.stderr, r.stderr
        assert r.stdout == ""
    assert sorted(os.listdir(tmp_path)) == ["c.toml"]


def test_a_config_nested_too_deep_is_refused_naming_its_line(airpilot, tmp_path):
    # A 100 KB dotted key of 40,000 parts: toml++ recursed once per part and crashed (SIGSEGV).
    key = ".".join(["a"] * 40000)
    deep = tmp_path / "deep.toml"
    deep.write_text("# deep\n" + key + " = 1\n")
    sweep = tmp_path / "sweep.toml"
    sweep.write_text("[sweep]\nseeds = 1\n[sweep.axes]\n" + key + " = [1]\n")
    arrays = tmp_path / "arrays.toml"
    arrays.write_text("[task]\nfirst_target = " + "[" * 40000 + "\n")
    for args, where in ((["config", "--config", deep], f"{deep}:2:"),
                        (["sweep", deep, "--list"], f"{deep}:2:"),
                        (["sweep", sweep, "--list"], f"{sweep}:4:"),
                        (["config", "--config", arrays], f"{arrays}:2:"),
                        (["config", "--set", "task.first_target=" + "[" * 40000],
                         "--set task.first_target=")):
        r = run(airpilot, *args)
        assert r.returncode == 2, (args[:2], r.returncode, r.stderr[-300:])
        assert where in r.stderr and "nested deeper than 32 levels" in r.stderr, r.stderr[-300:]


def test_a_base_chain_too_deep_or_a_base_that_is_no_file_is_refused_at_its_key(airpilot, tmp_path):
    for i in range(17):  # f0 -> f1 -> ... -> f16: 17 files, one more than a chain may have
        (tmp_path / f"f{i}.toml").write_text(f'base = "f{i + 1}.toml"\n' if i < 16 else "")
    (tmp_path / "a.toml").write_text('base = "b.toml"\n')
    (tmp_path / "b.toml").write_text('base = "a.toml"\n')
    (tmp_path / "sub").mkdir()
    (tmp_path / "folder.toml").write_text('base = "sub"\n')
    (tmp_path / "device.toml").write_text('\nbase = "/dev/zero"\n')
    cases = {"f0.toml": (f"{tmp_path / 'f15.toml'}:1:8", "too deep (more than 16 files"),
             "a.toml": (f"{tmp_path / 'b.toml'}:1:8",
                        f"cycle of bases: {tmp_path / 'a.toml'} -> {tmp_path / 'b.toml'} -> "),
             "folder.toml": (f"{tmp_path / 'folder.toml'}:1:8",
                             "is not a regular file (a folder or a device)"),
             "device.toml": (f"{tmp_path / 'device.toml'}:2:8",
                             "is not a regular file (a folder or a device)")}
    for name, (where, what) in cases.items():
        r = run(airpilot, "config", "--config", tmp_path / name, timeout=120)
        assert r.returncode == 2, (name, r.stderr)
        assert where in r.stderr and what in r.stderr, (name, r.stderr)
        assert "no such file" not in r.stderr and (name == "a.toml") == ("cycle" in r.stderr)
    assert run(airpilot, "config", "--config", tmp_path / "f1.toml").returncode == 0  # 16 files


def test_an_output_through_a_symlink_is_locked_and_written_as_its_file(airpilot, tmp_path,
                                                                      tiny_shards):
    shards, merged = tiny_shards
    (tmp_path / "real").mkdir()
    link = tmp_path / "link.h5"
    os.symlink("real/m.h5", link)  # dangling until written
    # A writer holding the file's lock (OutputLock's protocol: flock on <file>.lock) keeps a
    # writer through the link out.
    with open(tmp_path / "real" / "m.h5.lock", "w") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        held.write("airpilot sweep (PID 4242)\n")
        held.flush()
        r = run(airpilot, "merge", *shards, "--out", link)
        assert r.returncode == 2 and "airpilot sweep (PID 4242)" in r.stderr, r.stderr
        assert not (tmp_path / "real" / "m.h5").exists()
    os.remove(tmp_path / "real" / "m.h5.lock")
    r = run(airpilot, "merge", *shards, "--out", link)
    assert r.returncode == 0, r.stderr
    assert os.path.islink(link)  # was: replaced by a regular file
    with h5py.File(tmp_path / "real" / "m.h5", "r") as f, h5py.File(merged, "r") as g:
        assert sorted(f["runs"]) == sorted(g["runs"])
    out = tmp_path / "run.h5"
    os.symlink("real/r.h5", out)
    r = run(airpilot, "run", "--set", "run.controller=px4-default", "--set",
            "evaluation.episodes=1", "--out", out)
    assert r.returncode == 0, r.stderr
    assert os.path.islink(out) and h5py.is_hdf5(tmp_path / "real" / "r.h5")
    assert sorted(os.listdir(tmp_path / "real")) == ["m.h5", "r.h5"]


def dead_pid():
    """The PID of a process that has ended: one started here and reaped."""
    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid


def temp_name(path, pid):
    """The temporary name process `pid` of this host writes `path` under (common/atomic_file.h)."""
    host = re.sub(r"[^A-Za-z0-9.-]", "_", socket.gethostname())
    return f"{path}.tmp.{host}.{pid}"


def test_temporary_files_a_kill_left_are_removed_by_the_next_write_of_the_output(
        airpilot, tmp_path, tiny_shards):
    # SIGKILL leaves <out>.tmp.<host>.<pid> (merge, results, checkpoints) and .NAME.tmp.<host>.<pid>
    # (render's video and frames); the next write of the same output removes those of ended
    # processes, never one of a process still running (this test's own).
    shards, _ = tiny_shards
    out = tmp_path / "m.h5"
    video = tmp_path / "v.mp4"
    frame = tmp_path / "frames" / ".frame_000003.png"
    (tmp_path / "frames").mkdir()
    dead = [temp_name(p, dead_pid()) for p in (out, tmp_path / ".v.mp4", frame)]
    live = [temp_name(p, os.getpid()) for p in (out, tmp_path / ".v.mp4", frame)]
    for name in dead + live:
        open(name, "w").write("left by a kill")
    r = run(airpilot, "merge", *shards, "--out", out)
    assert r.returncode == 0, r.stderr
    r = run(airpilot, "render", shards[0], "--run", "controller=px4-default", "--out", video,
            "--frames", tmp_path / "frames", "--set", "render.width=160", "--set",
            "render.height=120")
    assert r.returncode == 0, r.stderr
    assert [os.path.exists(n) for n in dead] == [False] * 3
    assert [os.path.exists(n) for n in live] == [True] * 3
    assert h5py.is_hdf5(out) and os.path.getsize(video) > 0


def model_with_timestep(folder, timestep):
    """A copy of the Clover's MJCF (scene and drone) in `folder` with <option timestep> replaced."""
    source = os.path.join(ROOT, "models/airframes/clover4")
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(source, "scene.xml")) as f:
        (folder / "scene.xml").write_text(f.read())
    with open(os.path.join(source, "clover4.xml")) as f:
        text = f.read()
    assert text.count('timestep="0.002"') == 1
    (folder / "clover4.xml").write_text(text.replace('timestep="0.002"', f'timestep="{timestep}"'))
    return folder / "scene.xml"


def test_a_model_timestep_beyond_the_step_bound_is_refused_naming_the_file(airpilot, tmp_path):
    # 1e-12 s: 4e10 physics steps per agent step, an eval that would never end.
    tiny = model_with_timestep(tmp_path / "tiny", "1e-12")
    r = run(airpilot, "eval", "--controller", "px4-default", "--episodes", "1",
            "--set", f"model.path={tiny}", timeout=120)
    assert r.returncode == 2, r.stderr
    assert (f"--set model.path={tiny}: model.path: {tiny} (or a file it includes): "
            '<option timestep="1e-12"> gives 4e+10 physics steps per agent step') in r.stderr, r.stderr
    assert "more than the 1000 allowed" in r.stderr and r.stdout == ""
    # Just inside the bound (1000 steps at 25 Hz): it flies.
    edge = model_with_timestep(tmp_path / "edge", "4e-05")
    r = run(airpilot, "eval", "--controller", "px4-default", "--episodes", "1", "--json",
            "--set", f"model.path={edge}", "--set", "task.episode_steps=100",
            "--set", "task.settle_steps=10", timeout=300)
    assert r.returncode == 0, r.stderr


def test_a_rate_error_of_the_model_timestep_names_the_model_file(airpilot, tmp_path):
    slow = model_with_timestep(tmp_path / "slow", "0.003")  # 333 Hz: the 500 Hz loops do not fit
    r = run(airpilot, "eval", "--controller", "px4-default", "--episodes", "1",
            "--set", f"model.path={slow}", timeout=120)
    assert r.returncode == 2, r.stderr
    assert (f"--set model.path={slow}: cascade.rate_loop_hz: must be <= the physics rate "
            f'333.333333 Hz (the physics rate is 1 / <option timestep="0.003"> of {slow}, '
            "model.path)") in r.stderr, r.stderr
    assert "(default)" not in r.stderr and "physics_rate_hz" not in r.stderr


def limit_address_space():
    import resource
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, resource.RLIM_INFINITY))


def test_too_many_envs_are_refused_with_the_estimate_not_mujocos_prompt(airpilot, tmp_path):
    """Under a 4 GiB address-space limit, 500000 envs were MuJoCo's "Could not allocate
    memory", "Press Enter to exit ..." (a read of stdin), exit 1 and MUJOCO_LOG.TXT here."""
    for args in (["bench", "--envs", "500000", "--threads", "1", "--seconds", "0.01"],
                 ["train", "--timesteps", "1024", "--set", "vec_env.num_envs=500000", "--out",
                  "t"]):
        r = run(os.path.abspath(airpilot), *args, cwd=tmp_path, stdin=subprocess.DEVNULL,
                preexec_fn=limit_address_space, timeout=300)
        assert r.returncode == 2, r.stderr
        assert "vec_env.num_envs = 500000: 500000 envs need about" in r.stderr, r.stderr
        assert "KiB per env: MuJoCo's mjData" in r.stderr and "(ulimit -v)" in r.stderr, r.stderr
        assert "Press Enter" not in r.stdout + r.stderr
        # No MUJOCO_LOG.TXT; train's output folder, made before the envs, holds at most the
        # record of the model files the training reads: no checkpoint, no policy.
        assert [f for f in os.listdir(tmp_path) if f != "t"] == []
        assert not os.path.exists(tmp_path / "t") or os.listdir(tmp_path / "t") in ([], ["inputs.txt"])


def test_a_mujoco_error_in_a_command_exits_1_with_its_message(airpilot, small_stack_scene,
                                                              tmp_path):
    """A MuJoCo error inside mj_step (a stack overflow on landing) in `eval`: exit 1 with
    MuJoCo's message, never its "Press Enter to exit ..." (a read of stdin) or MUJOCO_LOG.TXT."""
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    r = run(os.path.abspath(airpilot), "eval", "--controller", "px4-default", "--episodes", "1",
            "--set", f"model.path={small_stack_scene}", cwd=cwd, stdin=subprocess.DEVNULL,
            timeout=300)
    assert r.returncode == 1, r.stderr
    assert "airpilot eval: error: MuJoCo error: Stack overflow" in r.stderr, r.stderr
    assert "Press Enter" not in r.stdout + r.stderr
    assert os.listdir(cwd) == []


def test_a_track_reference_leaving_the_arena_or_without_a_positive_period_is_refused(airpilot,
                                                                                     tmp_path):
    """The track task's [track]: a period of 0 or less, or a reference that leaves task.arena_*,
    is exit 2 naming the key (file:line, or the --set that set it); goto does not check a
    reference it does not fly."""
    config = tmp_path / "track.toml"
    config.write_text('[train]\ntask = "track"\n[track]\nshape = "circle"\nperiod = 0\n')
    r = run(airpilot, "config", "--config", config)
    assert r.returncode == 2, r.stderr
    assert f"{config}:5" in r.stderr and "track.period" in r.stderr, r.stderr
    assert "must be > 0" in r.stderr, r.stderr
    arena = ["task.arena_max=[1.5, 15, 6]", "task.first_target=[1, 1, 1.5]",
             "task.target_box_max=[1, 6, 2.5]", "evaluation.target=[1, 1, 1.5]"]
    for sets, key, why in ((["track.period=-2"], "--set track.period=-2", "must be > 0"),
                           (["track.size=6"], "--set track.size=6", "leaves the arena"),
                           (["track.height=7"], "--set track.height=7", "leaves the arena"),
                           (arena, "--set task.arena_max", "leaves the arena")):
        r = run(airpilot, "config", "--set", "train.task=track",
                *[a for s in sets for a in ("--set", s)])
        assert r.returncode == 2, (sets, r.stderr)
        assert key in r.stderr and why in r.stderr, (sets, r.stderr)
        assert "Traceback" not in r.stderr and "internal error" not in r.stderr
    # The same size under goto: not flown, not checked, and no [track] in its resolved config.
    r = run(airpilot, "config", "--set", "track.size=6")
    assert r.returncode == 0, r.stderr
    assert "[track]" not in r.stdout
    # eval flies legs: the track task is refused, never flown as the goto task's legs.
    r = run(airpilot, "eval", "--controller", "px4-default", "--episodes", "1",
            "--set", "train.task=track")
    assert r.returncode == 2 and "train.task" in r.stderr and "track" in r.stderr, r.stderr
    # An unknown task lists the known ones, track among them.
    r = run(airpilot, "config", "--set", "train.task=trak")
    assert r.returncode == 2 and "track" in r.stderr, r.stderr


def test_an_airframe_that_cannot_be_used_is_refused_naming_the_file_and_the_key(airpilot,
                                                                               airframe_copy):
    def refused(*sets):
        r = run(airpilot, "config", *[a for s in sets for a in ("--set", s)], timeout=60)
        assert r.returncode == 2 and r.stdout == "", r.stderr
        return r.stderr

    e = refused("model.airframe=x9000")
    assert ("--set model.airframe=x9000: model.airframe: unknown airframe 'x9000'; known "
            "airframes: clover4") in e, e
    no_mjcf = airframe_copy("no_mjcf")
    os.remove(no_mjcf / "clover4.xml")
    e = refused(f"model.airframe_dir={no_mjcf}")
    assert f'{no_mjcf}/airframe.toml: mjcf: "clover4.xml": no such file {no_mjcf}/clover4.xml' in e, e
    no_site = airframe_copy("no_site", mjcf={'<site name="rotor3"': '<site name="rotor_c"',
                                             'site="rotor3"': 'site="rotor_c"'})
    e = refused(f"model.airframe_dir={no_site}")
    assert (f"(airframe MJCF {no_site}/clover4.xml): the model has no site named 'rotor3' "
            f"({no_site}/airframe.toml [names] rotors)") in e, e
    no_constant = airframe_copy("no_constant", toml={"motor_constant = 8.54858e-06": ""})
    e = refused(f"model.airframe_dir={no_constant}")
    assert f"{no_constant}/airframe.toml: [rotor] motor_constant: missing" in e, e
    km = airframe_copy("km", toml={"moment_constant = 0.06": "moment_constant = 0.05"})
    e = refused(f"model.airframe_dir={km}")
    assert (f"{km}/clover4.xml): actuator 'rotor1' has gear (0 0 1 0 0 -0.06), which must be "
            f"(0 0 1 0 0 -0.05) for {km}/airframe.toml [rotor] moment_constant = 0.05") in e, e
    # The same folder through a room: the room's airframe.xml is that airframe's MJCF.
    e = refused(f"model.airframe_dir={km}", "model.path=models/scenes/forest.xml")
    assert f"[rotor] moment_constant = 0.05" in e and "forest.xml" in e, e
