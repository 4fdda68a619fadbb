"""An env from two Python threads, across os.fork(), out of memory and after a MuJoCo error
(issue 29, points 6-8): each in its own Python process, so that a crash, a hang or a prompt
fails the test (exit status, timeout, stdin a pipe never written) instead of killing pytest."""
import json
import os
import subprocess
import sys
import textwrap

import pytest

from support import PACKAGE, PYDEPS, ROOT


def python(script, tmp_path, timeout=300):
    """Runs `script` in a fresh /usr/bin/python3 with the package, in an empty folder (which
    must stay empty: no MUJOCO_LOG.TXT), stdin an open pipe nobody writes to."""
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([PACKAGE, PYDEPS]))
    p = subprocess.Popen([sys.executable, "-c", textwrap.dedent(script)], cwd=cwd, env=env,
                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        pytest.fail(f"hung (killed after {timeout} s): {out}\n{err}")
    assert os.listdir(cwd) == [], os.listdir(cwd)
    assert "Press Enter" not in out + err
    return p.returncode, out, err


TWO_THREADS = """
    import json, sys, threading
    import numpy as np
    import airpilot

    kind = sys.argv[1] if len(sys.argv) > 1 else "{kind}"
    if kind == "vec":
        env = airpilot.make_vec_env(8, threads=2)
        env.reset()
        step = lambda: env.step(np.zeros((8, 3), np.float32))
    else:
        env = airpilot.make_env()
        env.reset(seed=0)
        def step():
            if env.step(np.zeros(3, np.float32))[3]:
                env.reset()
    counts = {{"steps": 0, "in_use": 0, "other": []}}
    lock = threading.Lock()

    def work():
        for _ in range(3000):
            try:
                step()
                with lock:
                    counts["steps"] += 1
            except RuntimeError as e:
                with lock:
                    if "in use by another thread" in str(e):
                        counts["in_use"] += 1
                    elif "call reset()" not in str(e):  # the other thread ended the episode
                        counts["other"].append(str(e))

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    step()  # still whole
    print(json.dumps(counts))
"""


@pytest.mark.parametrize("kind", ["single", "vec"])
def test_an_env_entered_from_a_second_thread_raises_instead_of_crashing(kind, tmp_path):
    """Both threads step one env, 3000 times each: every step either runs alone or raises
    RuntimeError "in use by another thread" (main segfaulted, rc -11, or deadlocked)."""
    rc, out, err = python(TWO_THREADS.format(kind=kind), tmp_path)
    assert rc == 0, err
    counts = json.loads(out)
    assert counts["other"] == []
    assert counts["in_use"] > 0 and counts["steps"] > 0, counts  # they did meet


FORK = """
    import os, sys, time
    import numpy as np
    import airpilot

    vec = airpilot.make_vec_env(4, threads=2, seed=3,
                                overrides={"disturbances.noise_level": "onboard"})
    vec.reset()
    rng = np.random.default_rng(0)
    actions = [rng.uniform(-1, 1, (4, 3)).astype(np.float32) for _ in range(30)]
    for a in actions[:10]:
        vec.step(a)  # the pool's workers run before the fork

    def rest():
        return np.array([vec.step(a)[0] for a in actions[10:]])

    child = os.fork()
    if child == 0:
        try:
            np.save("OUT", rest())
        finally:
            os._exit(0)
    ours = rest()
    deadline = time.monotonic() + 120
    while True:
        pid, status = os.waitpid(child, os.WNOHANG)
        if pid:
            break
        if time.monotonic() > deadline:
            os.kill(child, 9)
            sys.exit("the child hung")
        time.sleep(0.05)
    assert os.waitstatus_to_exitcode(status) == 0, status
    theirs = np.load("OUT")
    assert np.array_equal(ours, theirs), "the child stepped to other numbers"
    vec.step(actions[0])  # the parent's pool goes on
    print("ok")
"""


def test_a_vec_env_steps_on_in_a_forked_child_with_the_same_numbers(tmp_path):
    rc, out, err = python(FORK.replace("OUT", str(tmp_path / "child.npy")), tmp_path)
    assert rc == 0 and out.strip() == "ok", err


OUT_OF_MEMORY = """
    import resource
    import airpilot

    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, resource.RLIM_INFINITY))
    try:
        airpilot.make_vec_env(500000)
    except ValueError as e:
        print(e)
"""


def test_too_many_envs_raise_value_error_with_the_estimate_under_a_memory_limit(tmp_path):
    rc, out, err = python(OUT_OF_MEMORY, tmp_path)
    assert rc == 0, err
    assert "vec_env.num_envs = 500000: 500000 envs need about" in out, out
    assert "KiB per env: MuJoCo's mjData" in out and "(ulimit -v)" in out, out


MUJOCO_ERROR = """
    import numpy as np
    import airpilot

    overrides = {{"model.path": "{scene}"}}
    for env in (airpilot.make_env(overrides=overrides),
                airpilot.make_vec_env(4, threads=2, overrides=overrides)):
        vec = hasattr(env, "num_envs")
        env.reset() if vec else env.reset(seed=0)
        error = None
        for _ in range(500):
            try:
                if vec:
                    env.step(np.zeros((4, 3), np.float32))
                elif any(env.step(np.zeros(3, np.float32))[2:4]):
                    env.reset()
            except RuntimeError as e:
                error = str(e)
                break
        assert error is not None and "MuJoCo error: Stack overflow" in error, error
        try:
            env.step(np.zeros((4, 3) if vec else 3, np.float32))
            raise AssertionError("a failed env stepped on")
        except RuntimeError as e:
            assert "failed in an earlier call (MuJoCo error: Stack overflow)" in str(e), e
    print("ok")
"""


def test_a_mujoco_error_raises_runtime_error_and_the_env_refuses_later_calls(small_stack_scene,
                                                                             tmp_path):
    """A MuJoCo error inside mj_step (on this thread or a pool's worker) is RuntimeError, not
    MuJoCo's "Press Enter to exit ...", a read of stdin, exit 1 and MUJOCO_LOG.TXT."""
    rc, out, err = python(MUJOCO_ERROR.format(scene=small_stack_scene), tmp_path)
    assert rc == 0 and out.strip() == "ok", out + err
