"""SB3's PPO on our pendulum (airpilot.make_vec_env(env="pendulum")) against SB3's PPO on
Gymnasium's own Pendulum-v1, and our PPO (`airpilot train`) on our pendulum, with RL-Zoo's
Pendulum-v1 config without gSDE (4 envs, no normalisation, n_steps 1024, gamma 0.9, gae_lambda
0.95, 10 epochs, lr 1e-3, clip 0.2, batch 64, 100,000 steps), SEEDS seeds each; each trained
policy is scored by one protocol, whichever learner trained it: the mean raw return of 10
deterministic episodes (the Gaussian means, clipped to the action bounds) on a fresh env of its
kind, episode k of seed s started by reset(seed=10,000 + 10 s + k). Writes one JSON object (the
learner; per env kind: the seeds' returns and training wall times) for analysis/learners.py.

  PYTHONPATH=build/python:../shared/pydeps /usr/bin/python3 scripts/pendulum_parity.py \
      --seeds 5 --out out/learners/pendulum.json [--kind airpilot|gymnasium] [--learner ours]

--learner ours trains with `AIRPILOT_BIN train --config experiments/configs/pendulum.toml` (the
config's [ppo] overridden by the same values as SB3's, so both learners train by one config) and
scores its final.ckpt (airpilot._core.PpoPolicy); its wall time is the command's own wall_s
(training, its checkpoints and evaluations; not the process start), its CPU time the command's
user + sys (the process start included).
"""

import argparse
import json
import os
import resource
import subprocess
import tempfile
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
# SB3's PPO defaults that the Zoo's config leaves as they are, and its MlpPolicy (separate 64-64
# tanh networks, log std 0, Adam eps 1e-5): given to our PPO as well, so that neither learner
# trains on a default of its own.
SB3_DEFAULTS = dict(batch_size=64, vf_coef=0.5, max_grad_norm=0.5, normalize_advantage="true",
                    hidden_size=64, hidden_layers=2, shared_trunk="false", log_std_init=0.0,
                    adam_eps=1e-5, normalize_observations="false")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUR_CONFIG = os.path.join(ROOT, "experiments", "configs", "pendulum.toml")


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


def score(kind, act, seed):
    """The protocol of both learners: `act(obs)` (the deterministic action, clipped) on
    EPISODES fresh episodes of the seed's own start states."""
    env = (airpilot.make_env(env="pendulum", seed=10_000 + seed) if kind == "airpilot"
           else gymnasium.make("Pendulum-v1"))  # scored on its own starts: the same for both
    returns = []
    for episode in range(EPISODES):
        obs, _ = env.reset(seed=10_000 + seed * EPISODES + episode)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(act(obs))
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

    def act(obs):  # SB3's predict clips the action to the bounds
        if isinstance(env, VecNormalize):
            obs = env.normalize_obs(obs)
        return model.predict(obs[None, :], deterministic=True)[0][0]

    return {"seed": seed, "mean_return": score(kind, act, seed), "train_wall_s": wall}


def our_overrides():
    """`--set` arguments giving our PPO SB3's config: the Zoo's values, SB3's defaults, the
    envs and the budget."""
    sets = [f"ppo.{k}={v}" for k, v in {**ZOO, **SB3_DEFAULTS}.items()]
    return sets + [f"pendulum.num_envs={N_ENVS}", f"train.timesteps={STEPS}"]


def run_ours(seed, binary):
    """Our PPO by `airpilot train` (policy and envs seeded `seed`, as SB3's), scored by SB3's
    protocol from its final checkpoint."""
    with tempfile.TemporaryDirectory(prefix="pendulum_parity_") as tmp:
        out = os.path.join(tmp, "run")
        cmd = [binary, "train", "--config", OUR_CONFIG, "--seed", str(seed), "--out", out,
               "--json"]
        for s in our_overrides():
            cmd += ["--set", s]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        r = subprocess.run(cmd, capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if r.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
        trained = json.loads(r.stdout)
        policy = airpilot._core.PpoPolicy(trained["final_checkpoint"])
        probe = airpilot.make_env(env="pendulum")
        low, high = probe.action_space.low, probe.action_space.high

        def act(obs):
            return np.clip(policy.act(np.asarray(obs, np.float32)[None, :])[0], low, high)

        return {"seed": seed, "mean_return": score("airpilot", act, seed),
                "train_wall_s": trained["wall_s"], "timesteps": trained["timesteps"],
                # the whole command's CPU (user + sys): its wall time on an idle core
                "train_cpu_s": (after.ru_utime - before.ru_utime) + (after.ru_stime -
                                                                     before.ru_stime)}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--kind", choices=["airpilot", "gymnasium", "gymnasium_our_starts", "both"],
                   default="both", help="which pendulum (two processes, one each, use two cores)")
    p.add_argument("--learner", choices=["sb3", "ours"], default="sb3",
                   help="SB3's PPO, or ours by `airpilot train` (our pendulum only)")
    p.add_argument("--airpilot", default=os.environ.get(
        "AIRPILOT_BIN", os.path.join(ROOT, "build", "bin", "airpilot")),
        help="the airpilot binary for --learner ours (default $AIRPILOT_BIN or build/bin)")
    p.add_argument("--normalize", action="store_true",
                   help="VecNormalize observations and rewards (gamma 0.9) around the train env")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    kinds = ("airpilot", "gymnasium") if args.kind == "both" else (args.kind,)
    if args.learner == "ours" and (kinds != ("airpilot",) or args.normalize):
        p.error("--learner ours trains on our pendulum only (--kind airpilot), without "
                "--normalize")
    if args.learner == "ours" and not os.access(args.airpilot, os.X_OK):
        p.error(f"--airpilot {args.airpilot}: no airpilot binary there (build it, or set "
                "AIRPILOT_BIN)")
    result = {"config": dict(ZOO, n_envs=N_ENVS, timesteps=STEPS,
                             normalize="obs+reward" if args.normalize else "none",
                             eval_episodes=EPISODES),
              "learner": args.learner,
              "sb3_version": __import__("stable_baselines3").__version__,
              "gymnasium_version": gymnasium.__version__, "runs": {}}
    for kind in kinds:
        result["runs"][kind] = []
        for seed in range(args.seeds):
            r = (run_ours(seed, args.airpilot) if args.learner == "ours"
                 else run(kind, seed, args.normalize))
            print(f"{args.learner} on {kind} seed {seed}: mean return {r['mean_return']:.1f} "
                  f"in {r['train_wall_s']:.1f} s", flush=True)
            result["runs"][kind].append(r)
    with open(args.out + ".tmp", "w") as f:
        json.dump(result, f, indent=1)
    os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
