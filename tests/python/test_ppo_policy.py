"""airpilot._core.PpoPolicy: a checkpoint of `airpilot train` acting from Python, as
scripts/pendulum_parity.py scores our PPO by SB3's protocol. Its deterministic actions, clipped
and stepped through the Python pendulum from the evaluation's seed, give exactly the mean return
the command's own final evaluation reports; a file that is not a checkpoint is refused."""
import json
import subprocess

import numpy as np
import pytest

import airpilot
from airpilot import _core
from support import AIRPILOT

SETS = ["ppo.n_steps=64", "ppo.batch_size=64", "ppo.n_epochs=2", "pendulum.num_envs=2",
        "train.timesteps=256", "train.eval_episodes=3", "train.eval_seed=77",
        "train.checkpoint_interval=0", "train.eval_interval=0"]


def test_a_checkpoint_acts_as_the_command_evaluated_it(tmp_path):
    cmd = [AIRPILOT, "train", "--env", "pendulum", "--seed", "4", "--out", str(tmp_path / "run"),
           "--json"]
    for s in SETS:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    trained = json.loads(r.stdout)
    policy = _core.PpoPolicy(trained["final_checkpoint"])
    assert policy.timesteps == trained["timesteps"] == 256

    env = airpilot.make_env(env="pendulum", seed=77)
    low, high = env.action_space.low, env.action_space.high
    obs, _ = env.reset()
    total = 0.0
    for _ in range(3):
        done = False
        while not done:
            raw = policy.act(obs[None, :].astype(np.float32))
            assert raw.shape == (1, 1)
            obs, reward, terminated, truncated, _ = env.step(np.clip(raw[0], low, high))
            total += reward
            done = terminated or truncated
        obs, _ = env.reset()
    # The same episodes (the C++ side sums float rewards): equal to float precision.
    assert total / 3 == pytest.approx(trained["mean_return"], rel=1e-6)
    # Deterministic means: the same observations give the same actions; sampled ones differ.
    batch = np.tile(obs[None, :], (4, 1)).astype(np.float32)
    assert np.array_equal(policy.act(batch), policy.act(batch))
    assert not np.array_equal(policy.act(batch, deterministic=False), policy.act(batch))
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        policy.act(np.zeros((1, 2), np.float32))


def test_a_file_that_is_not_a_checkpoint_is_refused(tmp_path):
    bad = tmp_path / "final.ckpt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(Exception, match="final.ckpt"):
        _core.PpoPolicy(str(bad))
