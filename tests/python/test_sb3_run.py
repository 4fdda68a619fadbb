"""train.learner = "sb3": an SB3 run beside a PPO run in one small sweep lands in the results file
in the same schema, in the report, the figures and render; --resume finds it finished and --shard splits it like any
run; without SB3 importable it fails as bad input, nothing written."""
import json
import math
import os
import subprocess
import sys

import h5py
import pytest

from support import AIRPILOT, NO_PYDEPS, PACKAGE, PYDEPS, ROOT

SWEEP = """
[task]
episode_steps = 100

[ppo]
n_steps = 128
batch_size = 64
n_epochs = 2

[train]
timesteps = 256
eval_interval = 128
eval_episodes = 1
checkpoint_interval = 0

[evaluation]
episodes = 2
trajectories = 1

[sweep]
name = "learners"
seeds = 1

[sweep.axes]
"train.learner" = ["ppo", "sb3"]
"""


def environment(with_sb3=True):
    env = dict(os.environ)
    env["PYTHONPATH"] = PYDEPS if with_sb3 else ""
    return env


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    folder = tmp_path_factory.mktemp("learners")
    path = folder / "learners.toml"
    path.write_text(SWEEP)
    out = folder / "learners.h5"
    r = subprocess.run([AIRPILOT, "sweep", str(path), "--out", str(out), "--jobs", "2"],
                       env=environment(), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return path, out


def runs_by_learner(out):
    with h5py.File(out, "r") as f:
        runs = {}
        for run in f["runs"].values():
            runs[run["axes"].attrs["train.learner"]] = {
                "status": run.attrs["status"],
                "config": run["config_toml"][()].decode(),
                "episodes": len(run["training/episodes/timestep"]),
                "legs": len(run["training/legs/timestep"]),
                "gains": run["training/legs/mean_kp"][()],
                "evaluations": run["training/evaluations/timestep"][()],
                "updates": run["training/updates/timesteps"][()],
                "eval_legs": len(run["evaluation/legs/settled"]),
                "flights": len(run["trajectories"]),
            }
        return runs


def test_an_sb3_run_lands_in_the_results_file_in_the_same_schema(sweep):
    _, out = sweep
    runs = runs_by_learner(out)
    assert set(runs) == {"ppo", "sb3"}
    ppo, sb3 = runs["ppo"], runs["sb3"]
    assert 'learner = "sb3"' in sb3["config"] and 'learner = "ppo"' in ppo["config"]
    for run in (ppo, sb3):
        assert run["status"] == "complete"
        assert run["episodes"] > 0 and run["legs"] > 0 and run["eval_legs"] == 2
        assert run["flights"] == 1
        assert (run["gains"] > 0).all()
    # One update per rollout of 128 steps, an evaluation every 128 steps: as our PPO files them.
    assert list(sb3["updates"]) == list(ppo["updates"]) == [128, 256]
    assert list(sb3["evaluations"]) == list(ppo["evaluations"]) == [128, 256]


def test_the_report_treats_the_sb3_run_like_any_other(sweep):
    _, out = sweep
    r = subprocess.run([AIRPILOT, "report", str(out), "--json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "sb3" in r.stdout and "ppo" in r.stdout


def test_resume_finds_the_sb3_run_finished_and_shards_split_it(sweep, tmp_path):
    path, out = sweep
    before = runs_by_learner(out)
    r = subprocess.run([AIRPILOT, "sweep", str(path), "--out", str(out), "--resume"],
                       env=environment(), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    after = runs_by_learner(out)
    assert list(after["sb3"]["updates"]) == list(before["sb3"]["updates"])
    # Shard 1/2 holds the second run of the plan: the sb3 one.
    shard = tmp_path / "shard1.h5"
    r = subprocess.run([AIRPILOT, "sweep", str(path), "--out", str(shard), "--shard", "1/2"],
                       env=environment(), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    runs = runs_by_learner(shard)
    assert list(runs) == ["sb3"] and runs["sb3"]["status"] == "complete"


def test_without_sb3_an_sb3_run_is_bad_input_and_writes_nothing(tmp_path):
    path = tmp_path / "sb3.toml"
    path.write_text('[train]\nlearner = "sb3"\ntimesteps = 64\n')
    out = tmp_path / "run.h5"
    r = subprocess.run([AIRPILOT, "run", str(path), "--out", str(out)],
                       env=environment(with_sb3=False), capture_output=True, text=True)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "stable-baselines3" in r.stderr.lower() and "pip install" in r.stderr
    assert not out.exists()


def test_an_sb3_run_of_a_fixed_controller_or_the_pendulum_is_refused(tmp_path):
    path = tmp_path / "pendulum.toml"
    path.write_text('[train]\nlearner = "sb3"\nenv = "pendulum"\n')
    r = subprocess.run([sys.executable, "-m", "airpilot.sb3_run", str(path), "--out",
                        str(tmp_path / "x.h5")],
                       env=dict(environment(), PYTHONPATH=os.pathsep.join([PACKAGE, PYDEPS])),
                       capture_output=True, text=True)
    if "needs Gymnasium" in r.stderr:
        pytest.skip(NO_PYDEPS)
    assert r.returncode == 2 and "train.env" in r.stderr, r.stderr


def test_render_and_the_figures_take_the_sb3_run_like_any_other(sweep, tmp_path):
    _, out = sweep
    video = tmp_path / "sb3.mp4"
    r = subprocess.run([AIRPILOT, "render", str(out), "--run", "train.learner=sb3", "--out",
                        str(video), "--set", "render.width=160", "--set", "render.height=120"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                            "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0",
                            str(video)], capture_output=True, text=True)
    assert int(probe.stdout.strip()) > 10
    figures = os.path.join(ROOT, "analysis", "figures.py")
    r = subprocess.run([sys.executable, figures, str(out), "--out", str(tmp_path / "figures")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "figures" / "fig17_gains.png").exists()


STORE_RUN = """
[ppo]
n_steps = 128
batch_size = 64
n_epochs = 2
[train]
learner = "sb3"
timesteps = 512
eval_interval = 128
eval_episodes = 1
checkpoint_interval = 256
[evaluation]
episodes = 2
trajectories = 0
"""


def training_of(path):
    with h5py.File(path, "r") as f:
        run = next(iter(f["runs"].values()))
        t = run["training"]
        return {"updates": t["updates/policy_loss"][()].tolist(),
                "evaluations": t["evaluations/effective_speed_mps"][()].tolist(),
                "episodes": t["episodes/episode_return"][()].tolist(),
                "speed": float(run["evaluation/summary"].attrs["effective_speed_mps"])}


def test_sb3_runs_share_a_training_store_and_equal_runs_trained_alone(tmp_path):
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    config = tmp_path / "run.toml"
    config.write_text(STORE_RUN)
    store = tmp_path / "store"

    def run(name, *sets, shared=True):
        out = tmp_path / f"{name}.h5"
        cmd = [AIRPILOT, "run", str(config), "--out", str(out)]
        cmd += ["--train-store", str(store)] if shared else []
        for s in sets:
            cmd += ["--set", s]
        r = subprocess.run(cmd, env=environment(), capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        return training_of(out)

    first = run("airpilot")
    snapshots = sorted(os.listdir(next(store.iterdir()) / "sb3"))
    assert "256.curves" in snapshots and "512.zip" in snapshots
    # steady-state of the same training, and the smaller budget, load what the first run saved.
    steady, steady_alone = run("steady", "run.controller=steady-state"), run(
        "steady_alone", "run.controller=steady-state", shared=False)
    assert steady == steady_alone
    assert steady["updates"] == first["updates"]
    half, half_alone = run("half", "train.timesteps=256"), run(
        "half_alone", "train.timesteps=256", shared=False)
    assert half == half_alone
    assert len(half["updates"]) == 2 and half["updates"] == first["updates"][:2]


# Imported by the learner's python3 when first on its PYTHONPATH: at exit it writes the thread
# settings the learner ran with.
THREADS_PROBE = """
import atexit, json, os, sys

def report():
    seen = {n: os.environ.get(n) for n in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                                           "MKL_NUM_THREADS")}
    torch = sys.modules.get("torch")
    if torch is not None:
        seen.update(intra_op=torch.get_num_threads(), inter_op=torch.get_num_interop_threads())
    with open(os.environ["THREADS_PROBE_OUT"], "w") as f:
        json.dump(seen, f)

atexit.register(report)
"""


def test_the_learner_runs_torch_openmp_and_blas_on_one_thread(tmp_path):
    """`airpilot run --threads 2` of an SB3 run, from a shell that asks for 4 OpenMP and BLAS
    threads: the VecEnv gets its 2, but the learner starts with OMP_NUM_THREADS,
    OPENBLAS_NUM_THREADS and MKL_NUM_THREADS = 1 and trains with one intra-op and one inter-op
    torch thread (with 2, its idle OpenMP worker spun on a second core: docs/performance.md)."""
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    probe = tmp_path / "probe"
    probe.mkdir()
    (probe / "sitecustomize.py").write_text(THREADS_PROBE)
    path = tmp_path / "sb3.toml"
    path.write_text(SWEEP.split("[sweep]")[0].replace("[train]", '[train]\nlearner = "sb3"'))
    env = environment()
    env["PYTHONPATH"] = f"{probe}:{PYDEPS}"
    env.update(OMP_NUM_THREADS="4", OPENBLAS_NUM_THREADS="4", MKL_NUM_THREADS="4",
               THREADS_PROBE_OUT=str(tmp_path / "threads.json"))
    r = subprocess.run([AIRPILOT, "run", str(path), "--out", str(tmp_path / "run.h5"),
                        "--threads", "2"], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    seen = json.loads((tmp_path / "threads.json").read_text())
    assert seen == {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                    "intra_op": 1, "inter_op": 1}


def test_the_periodic_evaluation_asks_the_policy_once_per_step_for_the_episodes_flying(tmp_path):
    # SB3's evaluation episodes fly together: one policy call (one torch forward) per agent step
    # for all the episodes still flying, not one per episode and step.
    import numpy as np
    from airpilot import _core
    path = tmp_path / "sb3.toml"
    path.write_text('[task]\nepisode_steps = 100\n[train]\nlearner = "sb3"\ntimesteps = 64\n'
                    'eval_episodes = 4\n')
    session = _core.Sb3Run(str(path), str(tmp_path / "run.h5"), 1)
    rows = []

    def policy(observations):
        rows.append(observations.shape[0])
        return np.zeros((observations.shape[0], 3), np.float32)

    session.evaluate(policy, 64)
    assert rows[0] == 4 and len(rows) <= 100
    assert rows == sorted(rows, reverse=True)  # episodes leave the group, none comes back
    with pytest.raises(ValueError, match="returned 3 values for 4 observations; expected 12"):
        session.evaluate(lambda observations: np.zeros(3, np.float32), 64)


def test_a_diverging_sb3_run_reports_no_navigation_error_rather_than_a_number(tmp_path):
    """A Clover of 1e-9 kg diverges in its first step: the SB3 run completes, its --json has
    nav_error_m null (JSON has no NaN) and its file diverged_rate 1, never an error of 0."""
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    models = os.path.join(ROOT, "models", "airframes", "clover4")
    (tmp_path / "scene.xml").write_text(open(os.path.join(models, "scene.xml")).read())
    drone = open(os.path.join(models, "clover4.xml")).read()
    assert drone.count('mass="1.5"') == 1
    (tmp_path / "clover4.xml").write_text(drone.replace('mass="1.5"', 'mass="1e-9"'))
    config = SWEEP.split("[sweep]")[0].replace('[train]', '[train]\nlearner = "sb3"')
    path = tmp_path / "diverging.toml"
    path.write_text(f'[model]\npath = "{tmp_path / "scene.xml"}"\n' + config)
    out = tmp_path / "run.h5"
    r = subprocess.run([AIRPILOT, "run", str(path), "--out", str(out), "--json"],
                       env=environment(), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    printed = json.loads(r.stdout)
    assert printed["nav_error_m"] is None and printed["success_rate"] == 0, printed
    with h5py.File(out, "r") as f:
        (run,) = f["runs"].values()
        summary = run["evaluation/summary"].attrs
        assert run.attrs["status"] == "complete"
        assert summary["diverged_rate"] == 1 and math.isnan(summary["nav_error_m"])


def test_a_snapshot_save_removes_what_a_killed_learner_left(tmp_path):
    # A learner killed while saving leaves its temporary files in the training store; they carry
    # host and PID as the C++ writes' do, and the next save of the snapshot removes those whose
    # process has ended (never one of a running process: here the test's parent).
    from airpilot import _core, sb3_run

    class Model:
        def save(self, path):
            open(path, "wb").write(b"zip")

    class Env:
        obs_rms = None

        def save(self, path):
            open(path, "wb").write(b"pkl")

    class Session:
        def save_curves(self, path):
            open(path, "w").write("curves")

    ended = subprocess.Popen(["true"])
    ended.wait()

    def left(ext, pid):
        name = _core.temp_name(str(tmp_path / f"2048{ext}")).rsplit(".", 1)[0] + f".{pid}"
        open(name, "w").write("left by a kill")
        return name

    dead = [left(ext, ended.pid) for ext in (".zip", ".norm.pkl")]
    live = [left(ext, os.getppid()) for ext in (".zip", ".norm.pkl")]
    sb3_run.Snapshots(str(tmp_path), Session(), Env()).save(Model(), 2048)
    assert [os.path.exists(n) for n in dead] == [False, False]
    assert [os.path.exists(n) for n in live] == [True, True]
    assert (tmp_path / "2048.zip").read_bytes() == b"zip"
    assert (tmp_path / "2048.norm.pkl").read_bytes() == b"pkl"
    assert sorted(os.listdir(tmp_path)) == sorted(
        ["2048.zip", "2048.norm.pkl", "2048.curves"] + [os.path.basename(n) for n in live])


def test_a_flipped_byte_in_the_curves_of_an_sb3_snapshot_is_refused(tmp_path):
    # The SB3 run's own checkpoint file (.curves, beside SB3's .zip) is read through the
    # checkpoint reader: its CRC-32 is checked, whatever byte is damaged.
    from airpilot import _core
    path = tmp_path / "sb3.toml"
    path.write_text('[train]\nlearner = "sb3"\ntimesteps = 64\n')
    session = _core.Sb3Run(str(path), str(tmp_path / "run.h5"), 1)
    curves = tmp_path / "64.curves"
    session.save_curves(str(curves))
    session.load_curves(str(curves))  # whole, it loads
    good = curves.read_bytes()
    for at in (len(good) // 2, len(good) - 12):
        damaged = bytearray(good)
        damaged[at] ^= 0x10
        curves.write_bytes(bytes(damaged))
        with pytest.raises(ValueError, match="64.curves: corrupt: its CRC-32 does not match"):
            session.load_curves(str(curves))


def run_data(path):
    """Every dataset and attribute of a results file's one run but its wall_s: what a rerun of
    the same run must reproduce bit for bit."""
    import numpy as np
    data = {}
    with h5py.File(path, "r") as f:
        (run,) = f["runs"].values()

        def visit(name, item):
            for key, value in item.attrs.items():
                if key != "wall_s":
                    data[f"{name}@{key}"] = np.asarray(value).tobytes()
            if isinstance(item, h5py.Dataset):
                data[name] = np.asarray(item[()]).tobytes()

        visit("", run)
        run.visititems(visit)
    return data


def worker_jobs(folder, configs):
    """`airpilot worker`'s stdin for these configs (five NUL-terminated paths per job) and the
    jobs' files: config, results file, work folder, log, config folder."""
    jobs, text = [], b""
    for name, config in configs:
        toml = folder / f"{name}.toml"
        toml.write_text(config)
        job = [str(toml), str(folder / f"{name}.h5"), str(folder / name), str(folder / f"{name}.log"),
               str(folder)]
        jobs.append(job)
        text += b"".join(os.fsencode(field) + b"\0" for field in job)
    return jobs, text


# Imported by every python3 the sweep starts when first on its PYTHONPATH: notes the process's
# start in PROBE_STARTS; with PROBE_FAIL = "start" it exits 3 at once; with "raise" or "segv", the
# second run of the process that opens a training-store lock raises or dies by SIGSEGV there, once
# (PROBE_MARKER).
START_PROBE = """
import os, signal, sys

with open(os.environ["PROBE_STARTS"], "a") as f:
    f.write(f"{os.getpid()}\\n")
if os.environ.get("PROBE_FAIL") == "start":
    print("probe: this python3 cannot start", file=sys.stderr)
    os._exit(3)
_locks = [0]

def _hook(event, args):
    if event != "open" or not isinstance(args[0], str) or not args[0].endswith(os.sep + "lock"):
        return
    _locks[0] += 1
    marker = os.environ.get("PROBE_MARKER", "")
    if _locks[0] == 2 and os.environ.get("PROBE_FAIL") in ("raise", "segv") and \\
            not os.path.exists(marker):
        open(marker, "w").close()
        if os.environ["PROBE_FAIL"] == "segv":
            os.kill(os.getpid(), signal.SIGSEGV)
        raise RuntimeError("probe: this run fails")

sys.addaudithook(_hook)
"""


def probed_environment(tmp_path, fail=""):
    probe = tmp_path / "probe"
    probe.mkdir(exist_ok=True)
    (probe / "sitecustomize.py").write_text(START_PROBE)
    env = environment()
    env["PYTHONPATH"] = f"{probe}:{PYDEPS}"
    env.update(PROBE_STARTS=str(tmp_path / "starts"), PROBE_FAIL=fail,
               PROBE_MARKER=str(tmp_path / "failed_once"))
    return env


def python_starts(tmp_path):
    path = tmp_path / "starts"
    return len(path.read_text().split()) if path.exists() else 0


def test_a_run_done_second_in_a_reused_worker_equals_the_run_done_alone(tmp_path):
    """`airpilot worker --learner sb3` runs its jobs in one Python process (torch and SB3
    imported once); the second job's results file is, bit for bit, that of the same run done
    alone by `airpilot run` in a fresh process: nothing of the first run carries over."""
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    second = STORE_RUN.replace("[evaluation]\nepisodes = 2\ntrajectories = 0",
                               "[evaluation]\nepisodes = 3\ntrajectories = 2")
    first = "[run]\nseed = 3\n" + second.replace("n_epochs = 2", "n_epochs = 3")
    (tmp_path / "alone.toml").write_text(second)
    env = probed_environment(tmp_path)
    r = subprocess.run([AIRPILOT, "run", str(tmp_path / "alone.toml"), "--out",
                        str(tmp_path / "alone.h5"), "--threads", "1", "--train-store",
                        str(tmp_path / "store_alone")], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert python_starts(tmp_path) == 1
    jobs, stdin = worker_jobs(tmp_path, [("first", first), ("second", second)])
    r = subprocess.run([AIRPILOT, "worker", "--learner", "sb3", "--threads", "1", "--videos-dir",
                        str(tmp_path / "videos"), "--train-store", str(tmp_path / "store")],
                       input=stdin, env=env, capture_output=True)
    assert r.returncode == 0, r.stderr
    lines = [line for line in r.stdout.decode().splitlines() if line.startswith("worker")]
    assert lines == ["worker started", "worker finished 0"] * 2, r.stdout
    assert python_starts(tmp_path) == 2  # the one of `airpilot run` and the worker's one
    assert run_data(jobs[0][1]) != run_data(jobs[1][1])
    assert run_data(jobs[1][1]) == run_data(tmp_path / "alone.h5")


SB3_SWEEP = STORE_RUN.replace("timesteps = 512", "timesteps = 256").replace(
    "checkpoint_interval = 256", "checkpoint_interval = 128") + """
[sweep]
name = "sb3_workers"
seeds = 3
"""


def sb3_sweep(tmp_path, env, *extra):
    path = tmp_path / "sb3.toml"
    path.write_text(SB3_SWEEP)
    out = tmp_path / "sb3.h5"
    r = subprocess.run([AIRPILOT, "sweep", str(path), "--out", str(out), "--jobs", "1", *extra],
                       env=env, capture_output=True, text=True)
    statuses = {}
    if out.exists():
        with h5py.File(out, "r") as f:
            statuses = {int(run.attrs["seed"]): (run.attrs["status"], run.attrs.get("error", ""))
                        for run in f["runs"].values()}
    return r, statuses


@pytest.mark.parametrize("fail", ["raise", "segv"])
def test_a_failing_sb3_run_fails_alone_and_the_worker_goes_on_or_is_replaced(tmp_path, fail):
    """A sweep's SB3 runs share one Python worker. The second of three raises (its error in its
    log and the results file, the worker goes on: one Python process) or dies by SIGSEGV (the
    run is recorded killed by signal 11, a new worker takes the third: two processes); the other
    runs complete, and --resume completes the failed one."""
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    r, statuses = sb3_sweep(tmp_path, probed_environment(tmp_path, fail))
    assert r.returncode == 1, r.stderr
    failed = [seed for seed, (status, _) in statuses.items() if status == "failed"]
    assert len(statuses) == 3 and len(failed) == 1, statuses
    error = statuses[failed[0]][1]
    assert ("RuntimeError: probe: this run fails" if fail == "raise" else "signal 11") in error
    assert python_starts(tmp_path) == (1 if fail == "raise" else 2)
    r, statuses = sb3_sweep(tmp_path, probed_environment(tmp_path, fail), "--resume")
    assert r.returncode == 0, r.stderr
    assert [status for status, _ in statuses.values()] == ["complete"] * 3


def test_a_python_worker_that_cannot_start_fails_its_runs_instead_of_restarting_forever(
        tmp_path):
    """Every python3 exits 3 before reading a job: each worker fails the run it was started for,
    with the worker's own words; the sweep ends (exit 1) with three failed runs and one worker
    start per run, not a worker restarted for ever."""
    r, statuses = sb3_sweep(tmp_path, probed_environment(tmp_path, "start"))
    assert r.returncode == 1, r.stderr
    assert [status for status, _ in statuses.values()] == ["failed"] * 3, statuses
    for _, error in statuses.values():
        assert "its worker ended before starting it: exit status 3" in error, error
        assert "probe: this python3 cannot start" in error, error
    assert python_starts(tmp_path) == 3


def test_a_sweep_imports_torch_once_per_worker_not_once_per_run(tmp_path):
    """Three SB3 runs, one at a time: one Python process (the worker's), where each run had its
    own before."""
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    r, statuses = sb3_sweep(tmp_path, probed_environment(tmp_path))
    assert r.returncode == 0, r.stderr
    assert [status for status, _ in statuses.values()] == ["complete"] * 3
    assert python_starts(tmp_path) == 1


def test_the_final_evaluation_flies_together_with_the_numbers_of_row_by_row(tmp_path):
    """The run's evaluation (and its stored flights) asks the SB3 policy once per agent step for
    the episodes still flying, and its results are those of the same policy asked row by row."""
    import tomllib

    import numpy as np
    _sb3 = pytest.importorskip("airpilot._sb3", reason=NO_PYDEPS)
    from airpilot import _core
    from airpilot._vec_env import AirPilotVecEnv
    path = tmp_path / "sb3.toml"
    path.write_text('[task]\nepisode_steps = 100\n[train]\nlearner = "sb3"\ntimesteps = 64\n'
                    '[evaluation]\nepisodes = 3\ntrajectories = 2\n')
    first = _core.Sb3Run(str(path), str(tmp_path / "together.h5"), 1)
    ppo = tomllib.loads(first.config_toml)["ppo"]
    env = _sb3.wrap_env(AirPilotVecEnv(first.vec_env(), "clover"), ppo)
    policy = _sb3.deterministic_policy(_sb3.make_ppo(env, ppo), env)
    rows = []

    def together(observations):
        rows.append(observations.shape[0])
        return policy(observations)

    def row_by_row(observations):
        return np.concatenate([policy(observations[i:i + 1]) for i in range(len(observations))])

    first.finish(together, str(tmp_path / "v"), None, 0.0)
    second = _core.Sb3Run(str(path), str(tmp_path / "rows.h5"), 1)
    second.finish(row_by_row, str(tmp_path / "v"), None, 0.0)
    assert rows[0] == 3 and len(rows) <= 100 and rows == sorted(rows, reverse=True)
    assert run_data(tmp_path / "together.h5") == run_data(tmp_path / "rows.h5")


def test_ctrl_c_stops_a_sweep_of_sb3_runs_cleanly_and_resume_ends_with_the_same_data(tmp_path):
    """SIGINT to the sweep's process group (a terminal's Ctrl-C) while its Python worker runs the
    second of five SB3 runs: the sweep exits 1 keeping the runs completed, no process of it is
    left, and --resume ends with the data of an uninterrupted sweep."""
    import signal
    import time
    if not os.path.isdir(os.path.join(PYDEPS, "stable_baselines3")):
        pytest.skip(NO_PYDEPS)
    path = tmp_path / "sb3.toml"
    path.write_text(SB3_SWEEP.replace("seeds = 3", "seeds = 5"))
    whole, out = tmp_path / "whole.h5", tmp_path / "r.h5"
    r = subprocess.run([AIRPILOT, "sweep", str(path), "--out", str(whole), "--jobs", "1"],
                       env=environment(), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    sweep = subprocess.Popen([AIRPILOT, "sweep", str(path), "--out", str(out), "--jobs", "1",
                              "--commit-interval", "0"], env=environment(),
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                             start_new_session=True)
    deadline = time.time() + 300
    while not out.exists() and time.time() < deadline:
        time.sleep(0.02)
    os.killpg(sweep.pid, signal.SIGINT)
    _, err = sweep.communicate(timeout=60)
    assert sweep.returncode == 1, err
    with h5py.File(out, "r") as f:
        kept = [run.attrs["status"] for run in f["runs"].values()]
    assert 1 <= len(kept) < 5 and set(kept) == {"complete"}, kept
    def group_alive():
        try:
            os.killpg(sweep.pid, 0)
            return True
        except ProcessLookupError:
            return False
    deadline = time.time() + 30
    while group_alive() and time.time() < deadline:
        time.sleep(0.02)
    assert not group_alive()  # nothing of the sweep's group is left (its workers die with it)
    r = subprocess.run([AIRPILOT, "sweep", str(path), "--out", str(out), "--resume", "--jobs",
                        "1"], env=environment(), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "compare.py"), str(whole),
                        str(out)], capture_output=True, text=True)
    assert r.returncode == 0 and "same data" in r.stdout, r.stdout
