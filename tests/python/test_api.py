"""The airpilot package's contract without Gymnasium or SB3: configs and their errors, the env's
steps, determinism over thread counts, bad input, the GIL, memory, and the C++ evaluation."""
import gc
import json
import os
import resource
import shutil
import subprocess
import threading
import time

import numpy as np
import pytest

import airpilot
from support import AIRPILOT, ROOT


def test_resolve_config_is_the_toml_the_command_prints_and_overrides_apply():
    text = airpilot.resolve_config(overrides={"task.tolerance": 0.25, "vec_env.num_envs": 3})
    assert "[task]" in text and "tolerance = 0.25" in text and "num_envs = 3" in text


def test_a_wrong_key_raises_value_error_naming_it():
    with pytest.raises(ValueError, match="task.tolerancee"):
        airpilot.resolve_config(overrides={"task.tolerancee": 0.2})
    with pytest.raises(ValueError, match="task.tolerance"):
        airpilot.make_env(overrides={"task.tolerance": -1.0})


def test_a_config_file_that_does_not_exist_raises_value_error(tmp_path):
    with pytest.raises(ValueError, match="no_such.toml"):
        airpilot.make_vec_env(2, config=str(tmp_path / "no_such.toml"))


@pytest.mark.parametrize("kwargs, match", [
    ({"num_envs": 0}, "num_envs"),
    ({"num_envs": 2, "seed": -1}, "seed"),
    ({"num_envs": 2, "env": "cartpole"}, "env"),
    ({"num_envs": 2, "threads": 0}, "threads"),
])
def test_bad_vec_env_arguments_raise_value_error(kwargs, match):
    with pytest.raises(ValueError, match=match):
        airpilot.make_vec_env(**kwargs)


@pytest.mark.parametrize("kwargs, flag", [
    ({"num_envs": 0}, "vec_env.num_envs=0"),
    ({"num_envs": 2, "seed": -1}, "vec_env.seed=-1"),
    ({"num_envs": 2, "env": "cartpole"}, "train.env=cartpole"),
])
def test_bad_vec_env_arguments_get_the_command_lines_message(kwargs, flag):
    with pytest.raises(ValueError) as e:
        airpilot.make_vec_env(**kwargs)
    cli = subprocess.run([AIRPILOT, "config", "--set", flag], capture_output=True, text=True)
    assert cli.returncode == 2
    assert cli.stderr == f"airpilot config: {e.value}\n"


def test_the_clover_env_flies_and_reports_a_finished_leg_with_its_metrics():
    env = airpilot.make_env(seed=3, overrides={"task.episode_steps": 60})
    obs, info = env.reset(seed=3)
    assert obs.dtype == np.float32 and obs.shape == (3,)
    assert obs[0] == pytest.approx(np.linalg.norm([5, 5, 0.5]), abs=1e-3)  # PE to (5, 5, 1.5)
    done, steps = False, 0
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.zeros(3, np.float32))
        done = terminated or truncated
        steps += 1
    assert truncated and not terminated and steps == 60
    assert info["leg_done"] and info["leg"]["settled"] is False
    assert info["leg"]["distance_m"] == pytest.approx(np.linalg.norm([5, 5, 0.5]), rel=1e-6)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3, np.float32))


def test_actions_of_the_wrong_shape_raise_and_nan_actions_are_flagged():
    env = airpilot.make_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(4, np.float32))
    _, _, _, _, info = env.step(np.array([np.nan, 0, 0], np.float32))
    assert info["action_invalid"]
    _, _, _, _, info = env.step(np.array([5.0, 0, 0], np.float32))
    assert info["action_clipped"] and not info["action_invalid"]
    vec = airpilot.make_vec_env(2)
    vec.reset()
    with pytest.raises(ValueError, match="shape"):
        vec._core.step(np.zeros((3, 3), np.float32))


def test_a_leg_counts_its_invalid_actions_and_a_diverged_leg_has_no_error(tmp_path):
    """The leg metrics in info["leg"] are the evaluation's (docs/metrics.md): the steps whose
    action was non-finite (replaced, the flight goes on), and a leg whose physics diverged (a
    1e-9 kg Clover on its first step) reported with nav_error_m None, never 0."""
    env = airpilot.make_env(overrides={"task.episode_steps": 60})
    env.reset(seed=0)
    actions = [[np.nan, 0, 0], [0, 0, 0], [0, np.inf, 0], [np.nan] * 3] + [[0, 0, 0]] * 56
    for a in actions:
        _, _, terminated, truncated, info = env.step(np.array(a, np.float32))
    assert truncated and not terminated and info["leg_done"]
    assert info["leg"]["invalid_actions"] == 3 and info["leg"]["diverged"] is False
    assert np.isfinite(info["leg"]["nav_error_m"])
    models = os.path.join(ROOT, "models", "airframes", "clover4")
    shutil.copy(os.path.join(models, "scene.xml"), tmp_path)
    with open(os.path.join(models, "clover4.xml")) as f:
        drone = f.read()
    assert 'mass="1.5"' in drone
    (tmp_path / "clover4.xml").write_text(drone.replace('mass="1.5"', 'mass="1e-9"', 1))
    env = airpilot.make_env(overrides={"model.path": str(tmp_path / "scene.xml")})
    env.reset(seed=0)
    _, reward, terminated, truncated, info = env.step(np.zeros(3, np.float32))
    assert truncated and not terminated and info["diverged"] and reward == 0.0
    assert info["leg_done"] and info["leg"]["diverged"] is True
    assert info["leg"]["nav_error_m"] is None and info["leg"]["final_error_m"] is None


def rollout(threads, steps=120, env="clover", seed=7):
    # The Clover's seeded draws here: onboard sensor noise (its first target is fixed).
    overrides = {"disturbances.noise_level": "onboard"} if env == "clover" else None
    vec = airpilot.make_vec_env(4, threads=threads, seed=seed, env=env, overrides=overrides)
    obs = [vec.reset()]
    rewards = []
    rng = np.random.default_rng(0)
    for _ in range(steps):
        o, r, d, infos = vec.step(rng.uniform(-1, 1, (4, vec._core.spec()["action_size"])))
        obs.append(o)
        rewards.append(r)
    return np.array(obs), np.array(rewards)


@pytest.mark.parametrize("env", ["clover", "pendulum"])
def test_the_same_seed_gives_the_same_numbers_on_one_and_two_threads(env):
    o1, r1 = rollout(1, env=env)
    o2, r2 = rollout(2, env=env)
    assert np.array_equal(o1, o2) and np.array_equal(r1, r2)
    o3, _ = rollout(1, env=env, seed=8)
    assert not np.array_equal(o1, o3)


def test_env_i_is_seeded_seed_plus_i():
    # Env 1 of a VecEnv seeded 10 draws the pendulum start of env 0 of one seeded 11.
    a = airpilot.make_vec_env(2, seed=10, env="pendulum").reset()
    b = airpilot.make_vec_env(1, seed=11, env="pendulum").reset()
    assert np.array_equal(a[1], b[0]) and not np.array_equal(a[0], a[1])


@pytest.mark.parametrize("env", ["clover", "pendulum"])
def test_one_seed_is_one_stream(env):
    """make_env(seed=s), make_env().reset(seed=s), make_env(seed=s).reset(seed=s) and env 0 of
    make_vec_env(seed=s) fly the same numbers; env 2 of it is the env seeded s + 2 (docs/python.md)."""
    # The Clover's seeded draws: sensor noise and a wind of random heading (its first target is
    # fixed, so its first observation alone would not tell two seeds apart).
    overrides = ({"disturbances.noise_level": "onboard", "disturbances.wind_speed_max": 3.0}
                 if env == "clover" else None)
    size = airpilot.make_env(env=env).action_space.shape[0]

    def single(seed, made_with, reset_with):
        e = airpilot.make_env(env=env, seed=made_with, overrides=overrides)
        obs = [e.reset(seed=reset_with)[0]]
        for _ in range(15):
            obs.append(e.step(np.zeros(size, np.float32))[0])
        return np.array(obs)

    def vec_row(seed, i):
        vec = airpilot.make_vec_env(3, seed=seed, env=env, overrides=overrides)
        obs = [vec.reset()[i]]
        for _ in range(15):
            obs.append(vec.step(np.zeros((3, size), np.float32))[0][i])
        return np.array(obs)

    for s in (0, 5):
        flight = single(s, s, s)
        assert np.array_equal(flight, single(s, s, None))
        assert np.array_equal(flight, single(s, None, s))
        assert np.array_equal(flight, vec_row(s, 0))
        assert np.array_equal(single(s + 2, s + 2, s + 2), vec_row(s, 2))
        assert not np.array_equal(flight, single(s + 1, s + 1, s + 1))


def test_auto_reset_keeps_the_final_observation_and_the_truncation_flag():
    vec = airpilot.make_vec_env(2, env="pendulum", overrides={"pendulum.max_episode_steps": 5})
    vec.reset()
    for step in range(5):
        obs, rewards, dones, infos = vec.step(np.zeros((2, 1), np.float32))
    assert dones.all()
    for i in range(2):
        assert infos[i]["TimeLimit.truncated"] is True
        final = infos[i]["terminal_observation"]
        assert final.shape == (3,) and not np.array_equal(final, obs[i])


def test_stepping_releases_the_gil():
    vec = airpilot.make_vec_env(8, threads=1)
    vec.reset()
    actions = np.zeros((8, 3), np.float32)
    counts = {"other": 0}
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counts["other"] += 1

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.05)
    before = counts["other"]
    # A long C++ call: if it held the GIL, the counter would stand still meanwhile.
    vec._core.step(actions)  # warm
    start = counts["other"]
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 0.5:
        vec._core.step(actions)
    progress = counts["other"] - start
    stop.set()
    t.join()
    assert before > 0 and progress > 1000, progress


def rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() / 2**20


def test_creating_and_dropping_a_thousand_envs_leaves_memory_flat():
    def churn(n):
        for _ in range(n):
            env = airpilot.make_env()
            env.reset(seed=0)
            env.step(np.zeros(3, np.float32))
            del env
        gc.collect()

    churn(100)  # the model cache and allocator settle
    before = rss_mb()
    churn(1000)
    assert rss_mb() - before < 20, (before, rss_mb())


def test_evaluate_flies_a_python_policy_through_the_cpp_evaluation():
    mid = lambda obs: np.zeros((obs.shape[0], 3), np.float32)  # mid-range gains
    r = airpilot.evaluate(mid, controller="airpilot", episodes=2, seed=1000)
    assert r["controller"] == "airpilot" and r["episodes"] == 2 and len(r["per_leg"]) == 2
    assert r["success_rate"] == 1.0
    schedule = r["gain_schedule"]
    assert len(schedule["kp"]) > 10
    assert schedule["kp"][0] == pytest.approx((0.1 + 3.0) / 2, rel=1e-6)
    # The same flights as fixed-pid at mid-range gains, which the C++ baseline flies.
    fixed = airpilot.evaluate(None, controller="fixed-pid", episodes=2, seed=1000,
                              overrides={"baselines.kp": 1.55, "baselines.ki": 0.1,
                                         "baselines.kd": 1.0})
    assert fixed["per_leg"][0]["settling_time_s"] == pytest.approx(
        r["per_leg"][0]["settling_time_s"], abs=0.05)
    with pytest.raises(ValueError, match="needs a policy"):
        airpilot.evaluate(None, controller="airpilot", episodes=1)



def test_a_bad_config_file_raises_value_error_with_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[task]\ntolerance = -1.0\n")
    with pytest.raises(ValueError) as e:
        airpilot.resolve_config(str(bad))
    assert "bad.toml:2:" in str(e.value) and "task.tolerance" in str(e.value)
    cli = subprocess.run([AIRPILOT, "config", "--config", str(bad)], capture_output=True,
                         text=True)
    assert cli.returncode == 2
    assert cli.stderr == f"airpilot config: {e.value}\n"


def test_a_config_nested_too_deep_raises_value_error_naming_its_line(tmp_path):
    deep = tmp_path / "deep.toml"  # 100 KB: toml++ recursed once per part and crashed the process
    deep.write_text("# deep\n" + ".".join(["a"] * 40000) + " = 1\n")
    with pytest.raises(ValueError) as e:
        airpilot.resolve_config(str(deep))
    assert f"{deep}:2:" in str(e.value) and "nested deeper than 32 levels" in str(e.value)


def test_evaluate_returns_what_airpilot_eval_json_prints():
    ours = airpilot.evaluate(None, controller="fixed-pid", episodes=2, seed=1000)
    cli = subprocess.run([AIRPILOT, "eval", "--controller", "fixed-pid", "--episodes", "2",
                          "--seed", "1000", "--json"], capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    theirs = json.loads(cli.stdout)
    ours.pop("wall_s")
    theirs.pop("wall_s")
    assert ours == theirs


def test_the_vec_env_reports_finished_episodes_as_sb3s_monitor_does():
    vec = airpilot.make_vec_env(2, env="pendulum", overrides={"pendulum.max_episode_steps": 5})
    vec.reset()
    total = np.zeros(2)
    for _ in range(5):
        _, rewards, dones, infos = vec.step(np.zeros((2, 1), np.float32))
        total += rewards
    assert dones.all()
    for i in range(2):
        assert infos[i]["episode"]["l"] == 5
        assert infos[i]["episode"]["r"] == pytest.approx(total[i], rel=1e-5)


def test_rgb_array_renders_the_offscreen_frame_and_follows_the_flight():
    env = airpilot.make_env(render_mode="rgb_array", seed=0,
                            overrides={"render.width": 160, "render.height": 120})
    assert env.render_mode == "rgb_array"
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (120, 160, 3) and first.dtype == np.uint8 and first.std() > 5
    for _ in range(25):
        env.step(np.zeros(3, np.float32))
    later = env.render()
    assert later.shape == first.shape and np.abs(later.astype(int) - first).mean() > 1
    # The trail (amber, unlit) is drawn behind the drone once it has flown.
    amber = (later[..., 0] > 200) & (later[..., 1] > 150) & (later[..., 1] < 220) & \
        (later[..., 2] < 60)
    assert amber.sum() > 0
    assert airpilot.make_env().render() is None
    with pytest.raises(ValueError, match="render_mode"):
        airpilot.make_env(render_mode="human")
    with pytest.raises(ValueError, match="Clover"):
        airpilot.make_env(env="pendulum", render_mode="rgb_array")


# Issue 29, point 16: the Python API's misuse raises, naming what was wrong.
def test_a_closed_env_or_vec_env_says_it_was_closed():
    env = airpilot.make_env()
    env.reset(seed=0)
    env.close()
    for call in (lambda: env.step(np.zeros(3, np.float32)), lambda: env.reset(seed=0)):
        with pytest.raises(RuntimeError, match=r"closed \(close\(\) was called\)"):
            call()
    vec = airpilot.make_vec_env(2)
    vec.reset()
    vec.close()
    for call in (vec.reset, lambda: vec.step(np.zeros((2, 3), np.float32)), vec.step_wait):
        with pytest.raises(RuntimeError, match=r"VecEnv was closed \(close\(\) was called\)"):
            call()


def test_step_wait_without_step_async_says_so():
    vec = airpilot.make_vec_env(2)
    vec.reset()
    with pytest.raises(RuntimeError, match="step_wait\\(\\) without step_async"):
        vec.step_wait()
    vec.step_async(np.zeros((2, 3), np.float32))
    vec.step_wait()
    with pytest.raises(RuntimeError, match="without step_async"):  # one wait per async
        vec.step_wait()


def test_vec_env_seed_reseeds_env_i_with_seed_plus_i_at_the_next_reset():
    """SB3's VecEnv.seed (what set_random_seed calls): env i gets seed + i at the next reset,
    the stream env i of make_vec_env(seed=seed) has; the seeds are returned."""
    noisy = {"disturbances.noise_level": "onboard"}

    def flight(vec):
        obs = [vec.reset()]
        for _ in range(10):
            obs.append(vec.step(np.zeros((2, 3), np.float32))[0])
        return np.array(obs)

    vec = airpilot.make_vec_env(2, seed=0, overrides=noisy)
    unseeded = flight(vec)
    assert vec.seed(7) == [7, 8]
    seeded = flight(vec)
    fresh = flight(airpilot.make_vec_env(2, seed=7, overrides=noisy))
    assert np.array_equal(seeded, fresh) and not np.array_equal(seeded, unseeded)
    again = flight(vec)  # the seeds are used once, as SB3's VecEnvs use them
    assert not np.array_equal(again, seeded)
    with pytest.raises(ValueError, match="seed"):
        vec.seed(-1)


def test_an_env_index_out_of_range_raises_index_error_naming_it():
    vec = airpilot.make_vec_env(2)
    assert vec.get_attr("render_mode", indices=[1]) == [None]
    assert vec.get_attr("render_mode", indices=-1) == [None]
    calls = [lambda: vec.get_attr("render_mode", indices=[5]),
             lambda: vec.set_attr("render_mode", None, indices=5),
             lambda: vec.env_method("get_images", indices=[0, 5]),
             lambda: vec.env_is_wrapped(object, indices=[5])]
    for call in calls:
        with pytest.raises(IndexError, match="env index 5 is out of range: this VecEnv has 2 envs"):
            call()


def test_evaluate_refuses_a_policy_for_a_controller_that_flies_none():
    mid = lambda obs: np.zeros((obs.shape[0], 3), np.float32)
    for controller in ("px4-default", "fixed-pid"):
        with pytest.raises(ValueError, match=f"controller '{controller}' flies no policy.*airpilot"):
            airpilot.evaluate(mid, controller=controller, episodes=1)


def test_a_huge_finite_float64_action_is_clipped_not_flagged_invalid():
    env = airpilot.make_env()
    env.reset(seed=0)
    for value in (1e300, -1e300, 1e39):
        _, _, _, _, info = env.step(np.array([value, 0, 0], np.float64))
        assert info["action_clipped"] and not info["action_invalid"], value
    for value in (np.inf, np.nan):  # not finite: still invalid
        _, _, _, _, info = env.step(np.array([value, 0, 0], np.float64))
        assert info["action_invalid"], value
    vec = airpilot.make_vec_env(2)
    vec.reset()
    _, _, _, infos = vec.step(np.array([[1e300, 0, 0], [0, -1e300, 0]], np.float64))
    assert all(i["action_clipped"] and not i["action_invalid"] for i in infos)


def test_tasks_come_from_the_env_registry_and_make_env_takes_one():
    names = [t["name"] for t in airpilot.tasks()]
    assert names[:2] == ["goto", "pendulum"]
    assert airpilot.tasks()[0]["aliases"] == ["clover"]
    swing = airpilot.make_env(task="pendulum", seed=1)
    obs, _ = swing.reset(seed=1)
    assert obs.shape == (3,) and swing.action_space.shape == (1,)
    drone = airpilot.make_env(task="goto", seed=1)
    assert drone.reset(seed=1)[0].shape == (3,) and drone.action_space.shape == (3,)
    vec = airpilot.make_vec_env(2, task="pendulum", seed=4)
    assert vec.reset().shape == (2, 3)


def test_the_track_task_from_python_flies_its_laps_and_reports_its_metrics():
    short = {"track.shape": "circle", "track.size": 1.5, "track.period": 4, "track.laps": 1}
    env = airpilot.make_env(task="track", seed=2, overrides=short)
    obs, _ = env.reset(seed=2)
    assert obs.shape == (3,) and env.action_space.shape == (3,)
    steps, done = 0, False
    while not done:  # fixed gains: Kp 1.55, Ki 0, Kd 0
        obs, reward, terminated, truncated, info = env.step(np.array([0, -1, -1], np.float32))
        steps, done = steps + 1, terminated or truncated
    assert steps == 100 and truncated and not terminated  # 1 lap x 4 s x 25 Hz
    metrics = info["track"]
    assert metrics["laps"] == 1 and not metrics["crashed"] and not metrics["diverged"]
    # 2.4 m/s around a 1.5 m circle: the gain law lags, but stays within the circle's diameter.
    assert 0 < metrics["rms_error_m"] <= metrics["max_error_m"] < 3.0
    # The tracking reward: -error x dt per step, so between -max error x 4 s and 0.
    assert -metrics["max_error_m"] * 4.0 <= info["episode_return"] < 0
    vec = airpilot.make_vec_env(2, task="track", seed=3, overrides=short)
    assert vec.reset().shape == (2, 3)
    with pytest.raises(ValueError, match="track.period"):
        airpilot.make_env(task="track", overrides={"track.period": 0})


def test_an_unknown_task_lists_the_known_ones_as_the_command_line_does():
    with pytest.raises(ValueError) as e:
        airpilot.make_env(task="trak")
    assert "known: goto, pendulum" in str(e.value)
    cli = subprocess.run([AIRPILOT, "config", "--set", "train.task=trak"], capture_output=True,
                         text=True)
    assert cli.returncode == 2
    assert cli.stderr == f"airpilot config: {e.value}\n"
    with pytest.raises(ValueError, match="train.task"):
        airpilot.make_vec_env(2, env="pendulum", task="goto")


def test_frames_are_the_drones_only():
    with pytest.raises(ValueError, match="rgb_array"):
        airpilot.make_env(task="pendulum", render_mode="rgb_array")


def test_make_env_and_make_vec_env_take_the_airframe(airframe_copy):
    """airframe= is model.airframe: an unknown one raises the command line's message listing the
    known ones; a folder of one's own (model.airframe_dir) flies another drone."""
    for make in (lambda a: airpilot.make_env(airframe=a), lambda a: airpilot.make_vec_env(2, airframe=a)):
        with pytest.raises(ValueError, match="unknown airframe 'x9000'; known airframes: clover4"):
            make("x9000")
    with pytest.raises(ValueError, match="airframe must be the name"):
        airpilot.make_env(airframe=3)

    def flown(env, steps=25):
        obs, _ = env.reset(seed=3)
        for _ in range(steps):
            obs, *_ = env.step(np.zeros(3, np.float32))
        env.close()
        return obs

    shipped = flown(airpilot.make_env())
    assert np.array_equal(flown(airpilot.make_env(airframe="clover4")), shipped)
    heavy = airframe_copy("heavy", mjcf={'mass="1.5"': 'mass="2.5"'})
    assert not np.array_equal(flown(airpilot.make_env(overrides={"model.airframe_dir": str(heavy)})),
                              shipped)
    vec = airpilot.make_vec_env(2, airframe="clover4", seed=3)
    assert vec.reset().shape[0] == 2
    vec.close()
