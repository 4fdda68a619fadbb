"""`python3 -m airpilot.sb3_run CONFIG --out RUN.h5`: one run with train.learner = "sb3", as
`airpilot run` does it with our PPO (which hands such runs to this module): SB3's PPO trains on
make_vec_env's C++ envs with the run's config and budget, the deterministic policy is evaluated
periodically and at the end by the C++ evaluation, and the run's results file is written by the
same C++ code, in the same schema (training episodes, legs with gains, evaluations, updates,
flights). Exit status as `airpilot run`: 0 done, 2 bad input, 1 any other failure.

With --train-store DIR (a sweep's shared training store), the model (SB3's zip), its
VecNormalize statistics and the training curves are kept at every train.checkpoint_interval as
DIR/<training key>/sb3/<timesteps>.*; a run whose budget has a snapshot there trains nothing. SB3
cannot resume bitwise, so a run without its snapshot trains from the start (snapshotting as it
goes): a sweep lists the largest budget first. The snapshot at T is the policy a run with budget T
trains, as PPO's learning does not depend on its total budget (constant rate and clip range).

Worker mode (`python3 -m airpilot.sb3_run --worker`, started by a sweep's `airpilot worker
--learner sb3`): the jobs of `airpilot worker` (five NUL-terminated paths each: config, results
file, work folder, log, config folder) read from stdin and run in turn by the same code as one
run, each with its stderr in its log, between the lines "worker started" and "worker finished
CODE" on stdout, so that torch and SB3 are imported once per worker instead of once per run. Every
run starts from the same global state (Python's, NumPy's and torch's random generators seeded
from its config, torch's thread counts and grad mode set), so its numbers are those of a run in a
fresh process. The worker exits at the end of stdin, and after a run that rendered videos (a
process keeps the GL backend it first used); a crash ends it with the run in flight, which the
sweep then records as failed, handing the rest to a new worker.

Threads: --threads (or vec_env.threads) are the VecEnv's; torch runs one intra-op and one inter-op
thread, and `airpilot run` starts this module with OMP_NUM_THREADS, OPENBLAS_NUM_THREADS and
MKL_NUM_THREADS = 1: the networks are too small to split, and idle OpenMP workers spin (with 2
torch threads a run took about 7 x the CPU time of one: docs/performance.md, issue 28).
"""

import argparse
import contextlib
import fcntl
import gc
import json
import math
import os
import shutil
import sys
import time
import tomllib

NO_SB3 = ("train.learner = \"sb3\" needs Gymnasium and Stable-Baselines3 on PYTHONPATH "
          "(pip install gymnasium==0.29.1 stable-baselines3==2.2.1)")


def parse(argv):
    p = argparse.ArgumentParser(prog="airpilot.sb3_run", description=__doc__.split("\n\n")[0])
    p.add_argument("file", nargs="?", help="run config (TOML), as `airpilot run` takes it")
    p.add_argument("--out", help="results file to write (HDF5)")
    p.add_argument("--worker", action="store_true",
                   help="run the jobs of `airpilot worker` from stdin, one after another")
    p.add_argument("--work-dir", default="", help="kept for `airpilot run`'s arguments")
    p.add_argument("--config-folder", default="",
                   help="where the config's relative paths resolve (default: its own folder)")
    p.add_argument("--videos-dir", default="", help="folder for the [render] videos")
    p.add_argument("--threads", type=int, default=0, help="VecEnv threads (torch runs one)")
    p.add_argument("--train-store", default="", help="training store shared with other runs")
    p.add_argument("--progress", action="store_true", help="print progress lines on stdout")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    args = p.parse_args(argv)
    if args.worker and (args.file or args.out):
        p.error("--worker takes its runs from stdin: no CONFIG or --out")
    if not args.worker and not (args.file and args.out):
        p.error("the following arguments are required: file, --out")
    return args


def progress_printer(enabled):
    def emit(phase, done, total):
        if enabled:
            print(f"progress {phase} {done} {total}", flush=True)
    return emit


@contextlib.contextmanager
def store_lock(folder):
    """Held while this run trains or reads its key: a second run of the key waits for it."""
    if not folder:
        yield
        return
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "lock"), "a") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        yield


class Snapshots:
    """<folder>/<timesteps>.zip (the SB3 model), .norm.pkl (VecNormalize) and .curves, each
    written under a temporary name and renamed; the .curves file, written last, marks a whole
    snapshot."""

    def __init__(self, folder, session, env):
        self.folder, self.session, self.env = folder, session, env

    def path(self, steps, ext):
        return os.path.join(self.folder, f"{steps}{ext}")

    def has(self, steps):
        return bool(self.folder) and os.path.exists(self.path(steps, ".curves"))

    def save(self, model, steps):
        if not self.folder:
            return
        from . import _core
        # Under the C++ writes' temporary names (host and PID), so that the next save of the same
        # snapshot removes what a killed learner left.
        for ext, save in ((".zip", model.save), (".norm.pkl", getattr(self.env, "save", None))):
            if ext == ".norm.pkl" and not hasattr(self.env, "obs_rms"):
                continue
            path = self.path(steps, ext)
            _core.remove_dead_temps(path)
            tmp = _core.temp_name(path)
            save(tmp)
            os.replace(tmp, path)
        self.session.save_curves(self.path(steps, ".curves"))

    def load(self, steps):
        from stable_baselines3.common.vec_env import VecNormalize
        from . import _sb3
        env = self.env
        if hasattr(env, "obs_rms"):
            env = VecNormalize.load(self.path(steps, ".norm.pkl"), env.venv)
            env.training = False
        model = _sb3.RecordingPPO.load(self.path(steps, ".zip"), env=env, device="cpu")
        self.session.load_curves(self.path(steps, ".curves"))
        return model, env


def train_or_load(session, args, config, emit):
    from . import _sb3
    from ._vec_env import AirPilotVecEnv
    ppo, train = config["ppo"], config["train"]
    env = _sb3.wrap_env(AirPilotVecEnv(session.vec_env(), "clover"), ppo)
    total, eval_every = int(train["timesteps"]), int(train["eval_interval"])
    ckpt_every = int(train["checkpoint_interval"])
    folder = (os.path.join(args.train_store, session.training_key, "sb3")
              if args.train_store else "")
    snapshots = Snapshots(folder, session, env)
    with store_lock(folder):
        if snapshots.has(total):
            model, env = snapshots.load(total)
            emit("train", total, total)
            return model, env
        model = _sb3.make_ppo(env, ppo)
        policy = _sb3.deterministic_policy(model, env)
        last = [0]

        def on_update(stats):
            session.add_update(stats)
            now = stats["timesteps"]
            if eval_every > 0 and now // eval_every != last[0] // eval_every:
                session.evaluate(policy, now)
            if ckpt_every > 0 and now // ckpt_every != last[0] // ckpt_every:
                snapshots.save(model, now)
            last[0] = now
            emit("train", now, total)

        model.on_update = on_update
        emit("train", 0, total)
        model.learn(total_timesteps=total)
        snapshots.save(model, model.num_timesteps)
        return model, env


def json_number(x):
    """JSON has no NaN or inf (a diverged evaluation's nav_error_m is NaN): null, as the C++
    --json outputs write them."""
    return x if math.isfinite(x) else None


def limit_torch_threads():
    """One intra-op and one inter-op thread, set before torch does any parallel work (the
    inter-op count can be set only then, and once)."""
    import torch
    torch.set_num_threads(1)
    if torch.get_num_interop_threads() != 1:
        torch.set_num_interop_threads(1)


def reset_global_state(config):
    """What a run in a fresh process starts from, whatever runs came before it in this one: the
    random generators of Python, NumPy and torch seeded as SB3 seeds them (from ppo.seed; SB3
    seeds them again when it builds the model), gradients on, one torch thread."""
    import torch
    from stable_baselines3.common.utils import set_random_seed
    limit_torch_threads()
    torch.set_grad_enabled(True)
    seed = config.get("ppo", {}).get("seed")
    set_random_seed(int(seed) if seed is not None else 0)


def run(args):
    from . import _core, _sb3
    start = time.monotonic()
    limit_torch_threads()
    session = _core.Sb3Run(args.file, args.out, args.threads, args.config_folder)
    config = tomllib.loads(session.config_toml)
    reset_global_state(config)
    emit = progress_printer(args.progress)
    model, env = train_or_load(session, args, config, emit)
    policy = _sb3.deterministic_policy(model, env)
    videos_dir = args.videos_dir or args.out + ".videos"
    summary = session.finish(policy, videos_dir, emit, time.monotonic() - start)
    if args.json:
        print(json.dumps({"id": summary["id"], "out": args.out, "wall_s": summary["wall_s"],
                          **{k: json_number(summary[k]) for k in
                             ("effective_speed_mps", "nav_error_m", "success_rate")}}))
    elif not args.progress:
        print(f"run {summary['id']} ({summary['controller']}, seed {summary['seed']}, sb3) in "
              f"{summary['wall_s']:.2f} s -> {args.out}: settled "
              f"{100 * summary['success_rate']:.0f} %, nav_error {summary['nav_error_m']:.3f} m, "
              f"effective_speed {summary['effective_speed_mps']:.3f} m/s")
    return 0


def execute(args):
    """One run: its exit status, its errors on stderr (as `airpilot run`'s)."""
    try:
        import stable_baselines3  # noqa: F401
    except ImportError as e:
        print(f"airpilot run: invalid argument: {NO_SB3} ({e})", file=sys.stderr)
        return 2
    try:
        return run(args)
    except ValueError as e:
        print(f"airpilot run: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - the run's log says what failed, as airpilot run's does
        print(f"airpilot run: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    finally:
        if not args.work_dir and os.path.isdir(args.out + ".work"):
            shutil.rmtree(args.out + ".work", ignore_errors=True)


def read_jobs(fd):
    """`airpilot worker`'s jobs from fd: five NUL-terminated fields each, until the end of the
    input (a partial job is no job)."""
    pending, fields = b"", []
    while True:
        chunk = os.read(fd, 65536)
        if not chunk:
            return
        pending += chunk
        *complete, pending = pending.split(b"\0")
        for field in complete:
            fields.append(os.fsdecode(field))
            if len(fields) == 5:
                yield fields
                fields = []


@contextlib.contextmanager
def stderr_to(path):
    """This process's stderr (fd 2: Python's and the C++ core's) in `path` while inside."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC, 0o644)
    except OSError:
        fd = -1
    if fd >= 0:
        os.dup2(fd, 2)
        os.close(fd)
    try:
        yield
    finally:
        sys.stderr.flush()
        os.dup2(saved, 2)
        os.close(saved)


def job_arguments(worker, job):
    """The arguments `airpilot run` hands a sweep's SB3 run (run_command.cc's HandToSb3)."""
    config, out, work, _, folder = job
    argv = [config, "--out", out, "--work-dir", work, "--config-folder", folder, "--progress"]
    if worker.videos_dir:
        argv += ["--videos-dir", worker.videos_dir]
    if worker.train_store:
        argv += ["--train-store", worker.train_store]
    if worker.threads > 0:
        argv += ["--threads", str(worker.threads)]
    return parse(argv)


def renders(config_path):
    try:
        with open(config_path, "rb") as f:
            return int(tomllib.load(f).get("render", {}).get("videos", 0)) > 0
    except (OSError, ValueError):
        return False


def work(worker):
    """The worker loop (see the module's text); returns its exit status."""
    for job in read_jobs(sys.stdin.fileno()):
        print("worker started", flush=True)
        if not all(job):
            code = 2
            print("airpilot worker: a job needs five non-empty paths (config, out, work dir, log, "
                  "config folder)", file=sys.stderr, flush=True)
        else:
            with stderr_to(job[3]):
                code = execute(job_arguments(worker, job))
        gc.collect()  # the run's model, envs and buffers, before the next run builds its own
        print(f"worker finished {code}", flush=True)
        if all(job) and renders(job[0]):
            break  # the next run gets a fresh process (and GL backend)
    return 0


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    return work(args) if args.worker else execute(args)


if __name__ == "__main__":
    sys.exit(main())
