"""AirPilotEnv: one C++ env (Clover or pendulum) behind Gymnasium's Env API."""

import json

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
    _Base = gymnasium.Env
except ImportError:  # the API stays the same; only the base class and spaces are missing
    gymnasium = None
    spaces = None
    _Base = object


def box(low, high):
    low, high = np.asarray(low, np.float32), np.asarray(high, np.float32)
    if spaces is None:
        return (low, high)
    return spaces.Box(low=low, high=high, dtype=np.float32)


_FLOAT32_MAX = float(np.finfo(np.float32).max)


def as_float32(actions):
    """Actions as float32, a finite value beyond float32's range clipped to its largest finite
    value first (in the caller's precision), so that 1e300 reaches the env as any other
    out-of-bounds value does (clipped to the bounds, info["action_clipped"]) instead of as inf
    (info["action_invalid"]); NaN and inf stay what they are."""
    a = np.asarray(actions)
    if a.dtype.kind == "f" and a.dtype.itemsize > 4:
        a = np.where(np.isfinite(a), np.clip(a, -_FLOAT32_MAX, _FLOAT32_MAX), a)
    return np.asarray(a, dtype=np.float32)


def closed_error(name):
    return RuntimeError(f"this {name} was closed (close() was called): make a new one")


def expand_info(info):
    """The C++ step info as a dict, the finished leg's metrics parsed under "leg"."""
    leg = info.pop("leg_json", None)
    if leg is not None:
        info["leg"] = json.loads(leg)
    return info


class AirPilotEnv(_Base):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(self, core, env_name, seed, render_mode=None):
        self._core = core
        self.env_name = env_name
        spec = core.spec()
        self.observation_space = box(spec["observation_low"], spec["observation_high"])
        self.action_space = box(spec["action_low"], spec["action_high"])
        self.max_episode_steps = spec["max_episode_steps"]
        self.render_mode = render_mode
        self._seeded = seed is not None
        self._needs_reset = True

    def reset(self, *, seed=None, options=None):
        core = self._live()
        if gymnasium is not None:
            super().reset(seed=seed)
        if seed is not None:
            if isinstance(seed, bool) or int(seed) < 0:
                raise ValueError(f"seed must be an integer >= 0, not {seed!r}")
            core.seed(int(seed))
        self._needs_reset = False
        return core.reset(), {}

    def _live(self):
        if self._core is None:
            raise closed_error("env")
        return self._core

    def step(self, action):
        core = self._live()
        if self._needs_reset:
            raise RuntimeError("call reset() before step() (and after an episode ended)")
        action = as_float32(action).reshape(-1)
        obs, reward, terminated, truncated, info = core.step(action)
        if terminated or truncated:
            self._needs_reset = True
        return obs, float(reward), bool(terminated), bool(truncated), expand_info(info)

    def render(self):
        """The current frame, (height, width, 3) uint8, with render_mode="rgb_array"."""
        if self.render_mode is None:
            return None
        return self._live().render()

    def close(self):
        self._core = None
