"""The AirPilot gym from Python: Gymnasium envs, Stable-Baselines3 VecEnvs and the C++ evaluation.

Public names (a contract, DESIGN.md): make_env, make_vec_env, evaluate, resolve_config. Every bad
config, key or value raises ValueError with the command line's message (file:line:column or the
override, and the key). Overrides are a dict of "section.key" -> value, as `--set section.key=value`.
"""

import json

import numpy as np

from . import _core
from ._vec_env import AirPilotVecEnv

__all__ = ["make_env", "make_vec_env", "evaluate", "resolve_config", "tasks", "AirPilotVecEnv"]

ENVS = ("clover", "pendulum")  # train.env's values (the key before train.task)


def tasks():
    """The env registry's tasks (experiments/config/env_registry.h), in order: dicts with name,
    aliases, doc, drone (flies the drone) and metrics (the names of its evaluation's metrics)."""
    return _core.tasks()


def _sets(overrides, env=None, task=None):
    """Overrides as `--set` arguments; TOML text for values that are not plain strings."""
    sets = []
    if overrides is not None:
        if not isinstance(overrides, dict):
            raise ValueError(f"overrides must be a dict of 'section.key' -> value, not {overrides!r}")
        for key, value in overrides.items():
            sets.append(f"{key}={_toml_value(value)}")
    if env is not None:
        sets.append(f"train.env={env}")
    if task is not None:
        sets.append(f"train.task={task}")
    return sets


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float, np.integer, np.floating)):
        return repr(float(value)) if isinstance(value, (float, np.floating)) else str(int(value))
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return str(value)


def _with_airframe(overrides, airframe):
    """airframe= as the key it stands for, model.airframe (a folder of models/airframes)."""
    if airframe is None:
        return overrides
    if not isinstance(airframe, str):
        raise ValueError(f"airframe must be the name of an airframe (a string), not {airframe!r}")
    overrides = dict(overrides or {})
    overrides["model.airframe"] = airframe
    return overrides


def _config(config):
    if config is None:
        return ""
    return str(config)


def _check_env_name(env, config=None, overrides=None):
    """An unknown env gets the command line's message for `--set train.env=...`."""
    if env not in ENVS:
        _core.resolve_config(_config(config), _sets(overrides, str(env)))
        raise ValueError(f"env must be one of {', '.join(ENVS)}, not {env!r}")


def _check_integer(name, value):
    if not isinstance(value, (int, np.integer)) or isinstance(value, bool):
        raise ValueError(f"{name} must be an integer, not {value!r}")


def _check_seed(seed, name="seed"):
    if seed is None:
        return
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise ValueError(f"{name} must be an integer >= 0, not {seed!r}")


def resolve_config(config=None, overrides=None):
    """The fully resolved configuration (TOML text) of a config file plus overrides."""
    return _core.resolve_config(_config(config), _sets(overrides))


def make_env(config=None, overrides=None, seed=None, env="clover", render_mode=None, task=None,
             airframe=None):
    """One env with Gymnasium's API (a gymnasium.Env when Gymnasium is importable).

    `task` is the env registry's name (train.task: "goto", the AirPilot point-to-point task, or
    "pendulum"; tasks() lists them); None keeps the config's (train.task, else train.env, whose
    values `env` still takes). An unknown task raises ValueError listing the known ones.
    reset(seed=None, options=None) -> (obs, info); step(a) -> (obs, reward, terminated,
    truncated, info), with the step's flags (action_clipped, action_invalid, diverged, crashed,
    out_of_bounds, settled, leg_done) and, when a leg ends, its metrics (docs/metrics.md) in
    info["leg"]. The env does not reset itself: call reset() after terminated or truncated.
    render_mode="rgb_array" (the Clover): render() returns the frame of `airpilot render`'s
    offscreen renderer, (render.height, render.width, 3) uint8, camera and quality from [render].
    airframe="x500" flies that folder of models/airframes (model.airframe; default clover4).
    """
    overrides = _with_airframe(overrides, airframe)
    _check_env_name(env, config, overrides)
    _check_seed(seed)
    from ._env import AirPilotEnv
    if render_mode not in AirPilotEnv.metadata["render_modes"] + [None]:
        raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
    seed_value = 0 if seed is None else int(seed)
    sets = _sets(overrides, env, task)
    core = _core.make_env(_config(config), sets, seed_value, rgb_array=render_mode == "rgb_array")
    return AirPilotEnv(core, env if task is None else task, seed, render_mode)


def make_vec_env(num_envs, threads=1, config=None, overrides=None, seed=0, env="clover",
                 task=None, airframe=None):
    """num_envs envs stepped together in C++ on `threads` threads, env i seeded seed + i.

    `task` and `airframe` as for make_env. A stable_baselines3 VecEnv when SB3 is importable (a
    plain class with the same methods otherwise): reset(), step_async/step_wait, auto-reset with
    infos[i]["terminal_observation"] and infos[i]["TimeLimit.truncated"], SB3's Monitor entry
    infos[i]["episode"] when an episode ends. See AirPilotVecEnv for what is copied and when.
    """
    overrides = _with_airframe(overrides, airframe)
    # The values are config keys (the task's: vec_env.num_envs, vec_env.threads, vec_env.seed,
    # or the pendulum's): out of range, the config's validation says so as `--set` would be told.
    _check_env_name(env, config, overrides)
    for name, value in (("num_envs", num_envs), ("threads", threads), ("seed", seed)):
        _check_integer(name, value)
    keys = _core.task_of(_config(config), _sets(overrides, env, task))
    if not keys["threads_key"] and threads < 1:  # this env's VecEnv has no threads key
        raise ValueError(f"threads must be >= 1, not {threads}")
    overrides = dict(overrides or {})
    overrides[keys["num_envs_key"]] = int(num_envs)
    overrides[keys["seed_key"]] = int(seed)
    if keys["threads_key"]:
        overrides[keys["threads_key"]] = int(threads)
    core = _core.make_vec_env(_config(config), _sets(overrides, env, task))
    return AirPilotVecEnv(core, env if task is None else task)


def evaluate(policy, config=None, overrides=None, controller="airpilot", episodes=10, seed=1000,
             targets="random", wind=0.0):
    """Flies `policy` (a callable: observations of shape (1, n) -> actions of shape (1, 3)) through
    the C++ evaluation of `airpilot eval`: the same targets (seeded by `seed`, or every episode to
    evaluation.target with targets="fixed") and metrics. Returns the dict of `airpilot eval
    --json`, the first leg's gain schedule included. `controller` is any of `airpilot eval`'s;
    the fixed ones (px4-default, fixed-pid, tuned-pid) take policy=None (a policy given to one
    of them raises ValueError: it would not be flown).
    """
    if not isinstance(episodes, (int, np.integer)) or isinstance(episodes, bool) or episodes < 1:
        raise ValueError(f"episodes must be an integer >= 1, not {episodes!r}")
    _check_seed(seed)
    if policy is not None and not callable(policy):
        raise ValueError("policy must be a callable (observations -> actions) or None")
    text = _core.evaluate_json(policy, _config(config), _sets(overrides), controller,
                               int(episodes), int(seed), targets, float(wind))
    return json.loads(text)
