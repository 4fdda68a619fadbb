"""SB3's PPO on our pendulum (airpilot.make_vec_env(env="pendulum")) against SB3's PPO on
Gymnasium's own Pendulum-v1, with RL-Zoo's Pendulum-v1 config without gSDE (4 envs, no
normalisation, n_steps 1024, gamma 0.9, gae_lambda 0.95, 10 epochs, lr 1e-3, clip 0.2, 100,000
steps), SEEDS seeds each; each trained policy is scored by the mean raw return
of 10 deterministic episodes on a fresh env of its kind (seeded 10,000 + seed). Writes one JSON
object (per env kind: the seeds' returns and wall times) for analysis/learners.py.

  PYTHONPATH=build/python:../shared/pydeps /usr/bin/python3 scripts/pendulum_parity.py \
      --seeds 5 --out out/learners/pendulum.json [--kind airpilot|gymnasium]
"""

import argparse
import json
import os
import time

import numpy as np
import torch

import airpilot
import gymnasium
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

ZOO = dict(n_steps=1024, gae_lambda=0.95, gamma=0.9, n_epochs=10, ent_coef=0.0,
           learning_rate=1e-3, clip_range=0.2)
STEPS = 100_000
N_ENVS = 4
EPISODES = 10


class OurStarts(gymnasium.Wrapper):
    """Gymnasium's Pendulum-v1 started from our pendulum's reset stream (env i seeded seed + i):
    the same dynamics with our start sequence, to tell an env difference from a seed effect."""

    def __init__(self, env, ours):
        super().__init__(env)
        self.ours = ours

    def reset(self, seed=None, options=None):
        _, info = self.env.reset(seed=seed)
        start, _ = self.ours.reset(seed=seed)
        self.env.unwrapped.state = np.array([np.arctan2(start[1], start[0]), start[2]])
        return self.env.unwrapped._get_obs(), info


def train_env(kind, seed, normalize=False):
    if kind == "airpilot":
        venv = airpilot.make_vec_env(N_ENVS, env="pendulum", seed=seed)
    elif kind == "gymnasium_our_starts":
        venv = sb3_make_vec_env(lambda: OurStarts(gymnasium.make("Pendulum-v1"),
                                                  airpilot.make_env(env="pendulum")),
                                n_envs=N_ENVS, seed=seed)
    else:
        venv = sb3_make_vec_env("Pendulum-v1", n_envs=N_ENVS, seed=seed)
    if normalize:
        return VecNormalize(venv, norm_obs=True, norm_reward=True, gamma=ZOO["gamma"])
    return venv


def score(kind, model, norm, seed):
    env = (airpilot.make_env(env="pendulum", seed=10_000 + seed) if kind == "airpilot"
           else gymnasium.make("Pendulum-v1"))  # scored on its own starts: the same for both
    returns = []
    for episode in range(EPISODES):
        obs, _ = env.reset(seed=10_000 + seed * EPISODES + episode)
        total, done = 0.0, False
        while not done:
            if isinstance(norm, VecNormalize):
                obs = norm.normalize_obs(obs)
            action, _ = model.predict(obs[None, :], deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action[0])
            total += float(reward)
            done = terminated or truncated
        returns.append(total)
    return float(np.mean(returns))


def run(kind, seed, normalize):
    torch.set_num_threads(1)
    start = time.monotonic()
    env = train_env(kind, seed, normalize)
    model = PPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **ZOO)
    model.learn(total_timesteps=STEPS)
    wall = time.monotonic() - start
    if isinstance(env, VecNormalize):
        env.training = False
    return {"seed": seed, "mean_return": score(kind, model, env, seed), "train_wall_s": wall}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--kind", choices=["airpilot", "gymnasium", "gymnasium_our_starts", "both"],
                   default="both", help="which pendulum (two processes, one each, use two cores)")
    p.add_argument("--normalize", action="store_true",
                   help="VecNormalize observations and rewards (gamma 0.9) around the train env")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    result = {"config": dict(ZOO, n_envs=N_ENVS, timesteps=STEPS,
                             normalize="obs+reward" if args.normalize else "none",
                             eval_episodes=EPISODES),
              "sb3_version": __import__("stable_baselines3").__version__,
              "gymnasium_version": gymnasium.__version__, "runs": {}}
    for kind in ("airpilot", "gymnasium") if args.kind == "both" else (args.kind,):
        result["runs"][kind] = []
        for seed in range(args.seeds):
            r = run(kind, seed, args.normalize)
            print(f"{kind} seed {seed}: mean return {r['mean_return']:.1f} "
                  f"in {r['train_wall_s']:.0f} s", flush=True)
            result["runs"][kind].append(r)
    with open(args.out + ".tmp", "w") as f:
        json.dump(result, f, indent=1)
    os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
