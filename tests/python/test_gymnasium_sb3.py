"""The envs against the real clients: Gymnasium's and SB3's env checkers, and SB3's PPO on
make_vec_env (../shared/pydeps; skipped with a reason where it is absent)."""
import warnings

import numpy as np
import pytest

import airpilot
from support import import_or_skip


@pytest.mark.parametrize("env", ["clover", "pendulum"])
def test_gymnasium_check_env_passes(env):
    gymnasium = import_or_skip("gymnasium")
    from gymnasium.utils.env_checker import check_env
    e = airpilot.make_env(env=env, seed=0)
    assert isinstance(e, gymnasium.Env)
    assert isinstance(e.observation_space, gymnasium.spaces.Box)
    assert e.observation_space.dtype == np.float32
    check_env(e, skip_render_check=True)


@pytest.mark.parametrize("env", ["clover", "pendulum"])
def test_sb3_check_env_passes(env):
    import_or_skip("stable_baselines3")
    from stable_baselines3.common.env_checker import check_env
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # SB3 recommends a [-1, 1] action box: a hint, not a fault
        check_env(airpilot.make_env(env=env, seed=0), warn=False)


def test_make_vec_env_is_an_sb3_vec_env_and_sb3_ppo_trains_on_it():
    sb3 = import_or_skip("stable_baselines3")
    from stable_baselines3.common.vec_env import VecEnv
    vec = airpilot.make_vec_env(4, threads=2, env="pendulum", seed=0)
    assert isinstance(vec, VecEnv)
    assert vec.env_is_wrapped(object) == [False] * 4
    assert len(vec.get_attr("env_name")) == 4
    from stable_baselines3.common.logger import Logger
    model = sb3.PPO("MlpPolicy", vec, n_steps=64, batch_size=64, n_epochs=2, seed=0, device="cpu")
    model.set_logger(Logger(folder=None, output_formats=[]))  # SB3's own makes /tmp/SB3-<time>
    model.learn(total_timesteps=512)
    assert model.num_timesteps >= 512
    obs = vec.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (4, 1)
