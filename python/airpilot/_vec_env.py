"""AirPilotVecEnv: N C++ envs stepped together on the C++ thread pool, as SB3's VecEnv.

What is copied and when: step_wait copies the actions into the C++ batch (one memcpy); the step
runs in C++ on the thread pool with the GIL released; then the observations and final
observations are copied out (one memcpy each), the rewards and flags into new arrays, and C++
builds one small info dict per env (the step's flags; SB3's "episode" entry when an episode ended).
Python touches only the envs whose episode or leg ended (terminal_observation, TimeLimit.truncated,
the leg's metrics). Nothing is shared between calls, so the returned arrays may be kept.
"""

import numpy as np

from ._env import as_float32, box, closed_error, expand_info

try:
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv as _Base
except ImportError:
    _Base = object


class AirPilotVecEnv(_Base):
    render_mode = None  # frames come from make_env(render_mode="rgb_array")

    def __init__(self, core, env_name):
        self._core = core
        self.env_name = env_name
        self.threads = core.threads
        self._actions = None
        self._attrs = {}  # before SB3's __init__, which reads render_mode through get_attr
        self._seeds = [None] * core.num_envs  # SB3's own (seed() -> the next reset's seeds)
        spec = core.spec()
        observation_space = box(spec["observation_low"], spec["observation_high"])
        action_space = box(spec["action_low"], spec["action_high"])
        if _Base is object:
            self.num_envs = core.num_envs
            self.observation_space = observation_space
            self.action_space = action_space
        else:
            super().__init__(core.num_envs, observation_space, action_space)

    def _live(self):
        if self._core is None:
            raise closed_error("VecEnv")
        return self._core

    def reset(self):
        core = self._live()
        if any(s is not None for s in self._seeds):
            core.seed(self._seeds)  # env i from the stream it would have been made with
            self._seeds = [None] * self.num_envs
        return core.reset()

    def step_async(self, actions):
        self._actions = self._batch(actions)

    def step_wait(self):
        if self._actions is None:
            self._live()
            raise RuntimeError("step_wait() without step_async(actions): call step_async first "
                               "(or step(actions), which does both)")
        actions, self._actions = self._actions, None
        return self._step(actions)

    def step(self, actions):
        # Not step_async + step_wait: those pass the actions through self._actions, which a
        # second thread entering this env would overwrite, and then the C++ side could not name
        # the real fault ("in use by another thread").
        return self._step(self._batch(actions))

    def _batch(self, actions):
        self._live()
        actions = np.ascontiguousarray(as_float32(actions))
        if actions.ndim == 1 and self.action_space.shape[0] == 1:
            actions = actions.reshape(self.num_envs, 1)  # SB3 squeezes 1-D actions
        return actions

    def _step(self, actions):
        obs, rewards, terminated, truncated, final_obs, infos, legs = self._live().step(actions)
        dones = terminated | truncated
        for i in np.flatnonzero(dones):
            infos[i]["terminal_observation"] = final_obs[i]
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        for i in legs:
            expand_info(infos[i])
        return obs, rewards, dones, infos

    def close(self):
        self._core = None

    # SB3's VecEnv protocol for attributes and methods of the sub-envs. The envs live in C++, so
    # the attributes are the vectorised env's own, one value per env.
    def _indices(self, indices):
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, (int, np.integer)):
            indices = [indices]
        indices = list(indices)
        for i in indices:
            if not -self.num_envs <= i < self.num_envs:
                raise IndexError(f"env index {i} is out of range: this VecEnv has {self.num_envs} "
                                 f"envs (indices 0 to {self.num_envs - 1})")
        return indices

    def get_attr(self, attr_name, indices=None):
        value = self._attrs.get(attr_name) if attr_name in self._attrs else getattr(self, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name, value, indices=None):
        self._indices(indices)
        self._attrs[attr_name] = value

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        method = getattr(self, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._indices(indices)]

    def seed(self, seed=None):
        """As SB3's VecEnv.seed: env i gets seed + i at the next reset() (a random seed for None),
        the stream env i of make_vec_env(seed=seed) starts with; returns the seeds."""
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
            raise ValueError(f"seed must be an integer >= 0, not {seed!r}")
        self._seeds = [int(seed) + i for i in range(self.num_envs)]
        return list(self._seeds)

    def get_images(self):
        return [None for _ in range(self.num_envs)]
